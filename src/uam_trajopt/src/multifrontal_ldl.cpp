// Multifrontal LDL^T with threshold pivoting (see multifrontal_ldl.h).
#include <uam_trajopt/multifrontal_ldl.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace uam_trajopt
{
namespace
{
// The front updates of eliminateFront: y[i] -= x[i] a, and y[i] -= x1[i] a1 + x2[i] a2. The front
// column and the new L column never overlap; saying so spares the short loops their alias checks.
void subtractScaled(double* __restrict y, const double* __restrict x, double a, int n)
{
  for (int i = 0; i < n; ++i)
    y[i] -= x[i] * a;
}

void subtractScaled2(double* __restrict y, const double* __restrict x1, double a1, const double* __restrict x2,
                     double a2, int n)
{
  for (int i = 0; i < n; ++i)
    y[i] -= x1[i] * a1 + x2[i] * a2;
}
}  // namespace

void MultifrontalLdl::analyse(int n, const std::vector<int>& row, const std::vector<int>& col)
{
  n_ = n;
  row_ = row;
  col_ = col;
  ordered_ = false;
  nodes_.clear();
  // the entries grouped by their lower-triangle column, for equilibrate()
  const int nnz = static_cast<int>(row.size());
  by_column_start_.assign(n + 1, 0);
  for (int k = 0; k < nnz; ++k)
    ++by_column_start_[std::min(row[k], col[k]) + 1];
  for (int j = 0; j < n; ++j)
    by_column_start_[j + 1] += by_column_start_[j];
  by_column_row_.resize(nnz);
  by_column_entry_.resize(nnz);
  std::vector<int> next(by_column_start_.begin(), by_column_start_.end() - 1);
  for (int k = 0; k < nnz; ++k)
  {
    const int t = next[std::min(row[k], col[k])]++;
    by_column_row_[t] = std::max(row[k], col[k]);
    by_column_entry_[t] = k;
  }
  by_column_abs_.resize(nnz);
}

/// Minimum degree on the explicit elimination graph. A node whose diagonal is zero (a constraint
/// row of a KKT matrix) waits until a neighbour with a nonzero diagonal is eliminated, which
/// fills its diagonal; so constraint rows come after one of their variables and rarely need
/// delaying. Then fundamental supernodes (a column joins the one before when it is that column's
/// parent and their structures nest) and the assembly tree.
void MultifrontalLdl::order(const double* values)
{
  const int n = n_;
  std::vector<double> diag(n, 0.0);
  std::vector<int> count(n, 0);
  for (size_t k = 0; k < row_.size(); ++k)
    if (row_[k] == col_[k])
      diag[row_[k]] += values[k];
    else
    {
      ++count[row_[k]];
      ++count[col_[k]];
    }
  std::vector<std::vector<int>> adj(n);
  for (int i = 0; i < n; ++i)
    adj[i].reserve(count[i]);
  for (size_t k = 0; k < row_.size(); ++k)
    if (row_[k] != col_[k])
    {
      adj[row_[k]].push_back(col_[k]);
      adj[col_[k]].push_back(row_[k]);
    }
  for (auto& a : adj)
  {
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
  }
  // two lazy bucket queues by degree: nodes with a nonzero diagonal, and the others; an entry is
  // stale when its node has been eliminated, its degree has changed or it has become ready
  struct Buckets
  {
    std::vector<std::vector<int>> of_degree;
    size_t lowest = 0;
    void push(size_t degree, int node)
    {
      if (degree >= of_degree.size())
        of_degree.resize(degree + 1);
      of_degree[degree].push_back(node);
      lowest = std::min(lowest, degree);
    }
  };
  Buckets ready, waiting;
  // dense rows (AMD's rule: degree > max(16, 10 sqrt(n)); the phase durations of a collocation
  // problem) are ordered last and their adjacency is not kept up to date: merging every
  // elimination into them made the ordering 20-40 ms on the EHang problems
  const size_t dense_degree = std::max<size_t>(16, static_cast<size_t>(10.0 * std::sqrt(static_cast<double>(n))));
  std::vector<char> covered(n), eliminated(n, 0), dense(n, 0);
  std::vector<int> dense_nodes;
  for (int i = 0; i < n; ++i)
  {
    covered[i] = diag[i] != 0.0;
    dense[i] = adj[i].size() > dense_degree;
    if (dense[i])
      dense_nodes.push_back(i);
    else
      (covered[i] ? ready : waiting).push(adj[i].size(), i);
  }
  // lowest-degree current entry of a queue, or -1
  auto popLowest = [&](Buckets& q, bool is_ready) -> int {
    for (; q.lowest < q.of_degree.size(); ++q.lowest)
    {
      std::vector<int>& bucket = q.of_degree[q.lowest];
      while (!bucket.empty())
      {
        const int v = bucket.back();
        bucket.pop_back();
        if (!eliminated[v] && adj[v].size() == q.lowest && (is_ready || !covered[v]))
          return v;
      }
    }
    return -1;
  };
  std::vector<int> order, pos(n);
  std::vector<std::vector<int>> structure(n);
  order.reserve(n);
  std::vector<int> mark(n, -1);
  while (static_cast<int>(order.size() + dense_nodes.size()) < n)
  {
    int v = popLowest(ready, true);
    if (v < 0)
      v = popLowest(waiting, false);
    if (v < 0)  // cannot happen (every change of a node re-queues it); never index with -1
      for (int i = 0; i < n && v < 0; ++i)
        if (!eliminated[i] && !dense[i])
          v = i;
    eliminated[v] = 1;
    pos[v] = static_cast<int>(order.size());
    order.push_back(v);
    const std::vector<int>& nb = adj[v];
    for (const int u : nb)
    {
      if (dense[u])
        continue;
      // adj[u] := adj[u] + nb - {u, v}
      std::vector<int>& au = adj[u];
      size_t kept = 0;
      for (const int w : au)
        if (w != v)
        {
          mark[w] = u;
          au[kept++] = w;
        }
      au.resize(kept);
      for (const int w : nb)
        if (w != u && mark[w] != u)
        {
          mark[w] = u;
          au.push_back(w);
        }
      if (covered[v])
        covered[u] = 1;
      (covered[u] ? ready : waiting).push(au.size(), u);
    }
    structure[v].swap(adj[v]);
  }
  for (size_t t = 0; t < dense_nodes.size(); ++t)
  {
    const int v = dense_nodes[t];
    pos[v] = static_cast<int>(order.size());
    order.push_back(v);
    structure[v].assign(dense_nodes.begin() + t + 1, dense_nodes.end());
  }
  for (auto& st : structure)
    std::sort(st.begin(), st.end(), [&](int a, int b) { return pos[a] < pos[b]; });

  constexpr size_t kMaxSupernodeColumns = 48;
  std::vector<int> node_of(n, -1);
  nodes_.clear();
  nodes_.reserve(n);
  for (int t = 0; t < n; ++t)
  {
    const int v = order[t];
    bool join = false;
    if (t > 0)
    {
      const int p = order[t - 1];
      join = !structure[p].empty() && structure[p][0] == v && structure[p].size() == structure[v].size() + 1 &&
             nodes_.back().columns.size() < kMaxSupernodeColumns;
    }
    if (!join)
      nodes_.emplace_back();
    nodes_.back().columns.push_back(v);
    node_of[v] = static_cast<int>(nodes_.size()) - 1;
  }
  amalgamate(structure, node_of);
  for (size_t s = 0; s < nodes_.size(); ++s)
  {
    Supernode& sn = nodes_[s];
    sn.static_rows = structure[sn.columns.back()];
    if (!sn.static_rows.empty())
    {
      sn.parent = node_of[sn.static_rows.front()];
      nodes_[sn.parent].children.push_back(static_cast<int>(s));
    }
  }
  for (size_t k = 0; k < row_.size(); ++k)
  {
    const int i = row_[k], j = col_[k];
    nodes_[node_of[pos[i] < pos[j] ? i : j]].entries.push_back({static_cast<int>(k), i, j, 0});
  }
  // where each entry lands in its front: columns first, then (delayed pivots), then static rows
  std::vector<int> column_at(n, -1), static_at(n, -1);
  for (Supernode& sn : nodes_)
  {
    for (size_t t = 0; t < sn.columns.size(); ++t)
      column_at[sn.columns[t]] = static_cast<int>(t);
    for (size_t t = 0; t < sn.static_rows.size(); ++t)
      static_at[sn.static_rows[t]] = static_cast<int>(t);
    const int columns = static_cast<int>(sn.columns.size());
    const size_t nf = sn.columns.size() + sn.static_rows.size();
    for (Supernode::Entry& e : sn.entries)
    {
      const int owner = pos[e.row] < pos[e.col] ? e.row : e.col, other = owner == e.row ? e.col : e.row;
      const int a = column_at[owner];
      const int b = column_at[other] >= 0 && node_of[other] == node_of[owner] ? column_at[other]
                                                                               : columns + static_at[other];
      e.offset = static_cast<int>(std::max(a, b) + static_cast<size_t>(std::min(a, b)) * nf);
    }
    for (const int g : sn.columns)
      column_at[g] = -1;
    for (const int g : sn.static_rows)
      static_at[g] = -1;
  }
  local_.assign(n, -1);
  ordered_ = true;
}

/// Relaxed supernodes (Duff and Reid's nemin, Ashcraft and Grimes): a supernode with fewer than
/// kAmalgamateColumns columns joins its parent when the parent has fewer too. Most fundamental
/// supernodes of a KKT matrix are single columns (1056 of 1284 on an EHang KKT, n = 3014), and
/// a front's bookkeeping cost more than its arithmetic; the merged front computes a few zeros.
/// The child's structure lies in its parent's front, so the merged front is the parent's plus the
/// child's columns (eliminated first).
void MultifrontalLdl::amalgamate(const std::vector<std::vector<int>>& structure, std::vector<int>& node_of)
{
  const int m = static_cast<int>(nodes_.size());
  std::vector<int> parent(m, -1), merged_into(m, -1);
  std::vector<size_t> columns(m);
  for (int s = 0; s < m; ++s)
  {
    const std::vector<int>& rows = structure[nodes_[s].columns.back()];
    parent[s] = rows.empty() ? -1 : node_of[rows.front()];
    columns[s] = nodes_[s].columns.size();
  }
  for (int s = 0; s < m; ++s)  // children before parents: a parent comes later in the order
  {
    const int p = parent[s];
    if (p >= 0 && columns[s] < kAmalgamateColumns && columns[p] < kAmalgamateColumns)
    {
      merged_into[s] = p;
      columns[p] += columns[s];
    }
  }
  std::vector<int> representative(m), new_index(m, -1);
  for (int s = m - 1; s >= 0; --s)
    representative[s] = merged_into[s] < 0 ? s : representative[merged_into[s]];
  std::vector<Supernode> merged;
  for (int s = 0; s < m; ++s)
    if (merged_into[s] < 0)
    {
      new_index[s] = static_cast<int>(merged.size());
      merged.emplace_back();
    }
  for (int s = 0; s < m; ++s)  // columns in pivot order: the absorbed children's first
  {
    Supernode& into = merged[new_index[representative[s]]];
    into.columns.insert(into.columns.end(), nodes_[s].columns.begin(), nodes_[s].columns.end());
  }
  for (int& node : node_of)
    node = new_index[representative[node]];
  nodes_.swap(merged);
}

/// Symmetric equilibration S A S, S = diag(s) > 0 (Ruiz: s_i /= sqrt(max_j |(S A S)_ij|), three
/// passes), so that the threshold tests compare entries of like size; S A S has the inertia of A.
/// Ipopt's KKT matrices mix barrier terms near 1e10 with O(1) entries: unscaled, Ipopt's raised
/// pivot tolerance (1e-6 .. 1e-4) delayed most pivots to a root front of 1000 rows.
void MultifrontalLdl::equilibrate(const double* values)
{
  // symmetric Ruiz scaling in the max norm, three passes: s_i /= sqrt(max_j |s_i a_ij s_j|).
  // The entries are walked column by column of the lower triangle, so a column's maximum stays in
  // a register and the absolute values are read in order. The first pass (S = I) takes the
  // absolute values as they are.
  auto rescale = [&]() {
    for (int i = 0; i < n_; ++i)
      if (largest_[i] > 0.0 && std::isfinite(largest_[i]))
        scale_[i] /= std::sqrt(largest_[i]);
  };
  largest_.assign(n_, 0.0);
  for (int j = 0; j < n_; ++j)
  {
    double column_max = largest_[j];
    for (int t = by_column_start_[j]; t < by_column_start_[j + 1]; ++t)
    {
      const int i = by_column_row_[t];
      const double v = std::fabs(values[by_column_entry_[t]]);
      by_column_abs_[t] = v;
      column_max = std::max(column_max, v);
      largest_[i] = std::max(largest_[i], v);
    }
    largest_[j] = std::max(largest_[j], column_max);
  }
  scale_.assign(n_, 1.0);
  rescale();
  for (int pass = 1; pass < 3; ++pass)
  {
    std::fill(largest_.begin(), largest_.end(), 0.0);
    for (int j = 0; j < n_; ++j)
    {
      const double sj = scale_[j];
      double column_max = largest_[j];
      for (int t = by_column_start_[j]; t < by_column_start_[j + 1]; ++t)
      {
        const int i = by_column_row_[t];
        const double v = by_column_abs_[t] * scale_[i] * sj;
        column_max = std::max(column_max, v);
        largest_[i] = std::max(largest_[i], v);
      }
      largest_[j] = std::max(largest_[j], column_max);
    }
    rescale();
  }
}

MultifrontalLdl::Status MultifrontalLdl::factorize(const double* values, double pivot_threshold)
{
  if (!ordered_)
    order(values);
  const double u = std::min(0.5, std::max(1e-12, pivot_threshold));
  negative_ = rank_ = delayed_ = two_by_two_ = largest_front_ = 0;
  equilibrate(values);
  for (Supernode& s : nodes_)
  {
    std::vector<int>& index = s.index;  // the front's indices, built in place
    index.clear();
    auto add = [&](int g) {
      if (local_[g] < 0)
      {
        local_[g] = static_cast<int>(index.size());
        index.push_back(g);
      }
    };
    for (const int g : s.columns)
      add(g);
    for (const int c : s.children)
      for (const int g : nodes_[c].delayed)
        add(g);
    const bool root = s.parent < 0;
    int nfs = static_cast<int>(index.size());
    const int first_static = nfs;
    for (const int g : s.static_rows)
      add(g);
    for (const int c : s.children)
      for (size_t t = nodes_[c].pivots; t < nodes_[c].index.size(); ++t)
        add(nodes_[c].index[t]);
    const int nf = static_cast<int>(index.size());
    if (root)
      nfs = nf;
    largest_front_ = std::max(largest_front_, nf);
    if (front_.size() < static_cast<size_t>(nf) * nf)
      front_.resize(static_cast<size_t>(nf) * nf);
    double* F = front_.data();
    for (int q = 0; q < nf; ++q)
      std::fill(F + static_cast<size_t>(q) * nf + q, F + static_cast<size_t>(q + 1) * nf, 0.0);
    const double* scale = scale_.data();
    const int columns = static_cast<int>(s.columns.size()), analysed_nf = columns + static_cast<int>(s.static_rows.size());
    if (first_static == columns && nf == analysed_nf)
      for (const Supernode::Entry& e : s.entries)  // no pivot delayed into this front: offsets as analysed
        F[e.offset] += values[e.value] * scale[e.row] * scale[e.col];
    else
    {
      // delayed pivots sit between the columns and the static rows, which move down by their number
      const int shift = first_static - columns;
      auto moved = [&](int p) { return p < columns ? p : p + shift; };
      for (const Supernode::Entry& e : s.entries)
      {
        const int row = moved(e.offset % analysed_nf), column = moved(e.offset / analysed_nf);
        F[row + static_cast<size_t>(column) * nf] += values[e.value] * scale[e.row] * scale[e.col];
      }
    }
    for (const int c : s.children)
    {
      Supernode& child = nodes_[c];
      const int m = static_cast<int>(child.index.size()) - child.pivots;
      relative_.resize(m);
      for (int p = 0; p < m; ++p)
        relative_[p] = local_[child.index[child.pivots + p]];
      for (int q = 0; q < m; ++q)
      {
        const int rq = relative_[q];
        const double* cq = &child.contribution[static_cast<size_t>(q) * m];
        for (int p = q; p < m; ++p)
        {
          const int rp = relative_[p];
          F[rp >= rq ? rp + static_cast<size_t>(rq) * nf : rq + static_cast<size_t>(rp) * nf] += cq[p];
        }
      }
      child.contribution.clear();
    }
    for (const int g : index)
      local_[g] = -1;
    if (!eliminateFront(s, nf, nfs, nf == nfs, u))
      return Status::Singular;
    delayed_ += static_cast<int>(s.delayed.size());
    rank_ += s.pivots;
  }
  return rank_ == n_ ? Status::Ok : Status::Singular;
}

/// Partial LDL^T of the front's fully-summed block [0, nfs) (the front holds its lower triangle).
/// A 1x1 pivot needs |a_jj| >= u max_i |a_ij|; a 2x2 pivot (j, r) needs
/// |D^-1| [max_i |a_ij|, max_i |a_ir|]^T <= 1/u (Duff-Reid). Where no fully-summed column passes,
/// the rest is delayed to the parent; a front with every row fully summed (the root) pivots by
/// Bunch-Kaufman instead, which always finds a stable pivot unless the remaining matrix is zero
/// (singular).
bool MultifrontalLdl::eliminateFront(Supernode& s, int nf, int nfs, bool all_summed, double u)
{
  double* F = front_.data();
  auto at = [&](int i, int j) -> double& { return F[i + static_cast<size_t>(j) * nf]; };
  auto sym = [&](int i, int j) { return i >= j ? at(i, j) : at(j, i); };
  // symmetric interchange of rows and columns p and q in the lower triangle
  auto swapIndex = [&](int p, int q) {
    if (p == q)
      return;
    if (p > q)
      std::swap(p, q);
    for (int j = 0; j < p; ++j)
      std::swap(at(p, j), at(q, j));
    std::swap(at(p, p), at(q, q));
    for (int i = p + 1; i < q; ++i)
      std::swap(at(i, p), at(q, i));
    for (int i = q + 1; i < nf; ++i)
      std::swap(at(i, p), at(i, q));
    std::swap(s.index[p], s.index[q]);
  };
  // max over rows i in [k, nf), i != j (and != skip) of |a_ij|; r: the fully-summed row attaining it
  auto columnMax = [&](int k, int j, int skip, int* r, double* rmax) {
    double cmax = 0.0;
    if (j == k && skip < 0 && !r)  // the leading column: contiguous below its diagonal
    {
      const double* column = &at(0, k);
      for (int i = k + 1; i < nf; ++i)
        cmax = std::max(cmax, std::fabs(column[i]));
      return cmax;
    }
    for (int i = k; i < nf; ++i)
    {
      if (i == j || i == skip)
        continue;
      const double v = std::fabs(i > j ? at(i, j) : at(j, i));
      cmax = std::max(cmax, v);
      if (r && i < nfs && v > *rmax)
      {
        *rmax = v;
        *r = i;
      }
    }
    return cmax;
  };
  s.block.assign(nfs, 0);
  s.d.assign(nfs, 0.0);
  s.e.assign(nfs, 0.0);
  l1_.resize(nf);
  l2_.resize(nf);
  double* l1 = l1_.data();
  double* l2 = l2_.data();
  auto eliminate1 = [&](int k) {
    const double d = at(k, k), inv_d = 1.0 / d;
    double* Fk = &at(0, k);
    for (int i = k + 1; i < nf; ++i)
      l1[i] = Fk[i] * inv_d;
    for (int q = k + 1; q < nf; ++q)
    {
      const double wq = Fk[q];
      if (wq == 0.0)
        continue;
      subtractScaled(&at(q, q), l1 + q, wq, nf - q);
    }
    for (int i = k + 1; i < nf; ++i)
      Fk[i] = l1[i];
    s.block[k] = 1;
    s.d[k] = d;
    if (d < 0.0)
      ++negative_;
  };
  auto eliminate2 = [&](int k) {
    const double a = at(k, k), b = at(k + 1, k), c = at(k + 1, k + 1), det = a * c - b * b;
    double* Fk = &at(0, k);
    double* Fk1 = &at(0, k + 1);
    const double ic = c / det, ib = b / det, ia = a / det;  // D^-1 = [c -b; -b a] / det
    for (int i = k + 2; i < nf; ++i)
    {
      l1[i] = ic * Fk[i] - ib * Fk1[i];
      l2[i] = ia * Fk1[i] - ib * Fk[i];
    }
    for (int q = k + 2; q < nf; ++q)
    {
      const double w1 = Fk[q], w2 = Fk1[q];
      if (w1 == 0.0 && w2 == 0.0)
        continue;
      subtractScaled2(&at(q, q), l1 + q, w1, l2 + q, w2, nf - q);
    }
    for (int i = k + 2; i < nf; ++i)
    {
      Fk[i] = l1[i];
      Fk1[i] = l2[i];
    }
    at(k + 1, k) = 0.0;
    s.block[k] = 2;
    s.block[k + 1] = 0;
    s.d[k] = a;
    s.d[k + 1] = c;
    s.e[k] = b;
    ++two_by_two_;
    if (det < 0.0)
      ++negative_;
    else if (a < 0.0)
      negative_ += 2;
  };

  int k = 0;
  while (k < nfs)
  {
    bool done = false;
    for (int j = k; j < nfs && !done; ++j)
    {
      const double ajj = std::fabs(at(j, j));
      if (ajj > 0.0 && ajj >= u * columnMax(k, j, -1, nullptr, nullptr))
      {
        swapIndex(j, k);
        eliminate1(k);
        k += 1;
        done = true;
        break;
      }
      if (k + 1 >= nfs)
        continue;
      double rmax = 0.0;
      int r = -1;
      columnMax(k, j, -1, &r, &rmax);
      if (r < 0)
        continue;
      const double a = at(j, j), b = sym(r, j), c = at(r, r), det = a * c - b * b;
      if (!(std::fabs(det) > 1e-14 * std::max(std::fabs(a * c), b * b)))
        continue;
      const double cj = columnMax(k, j, r, nullptr, nullptr), cr = columnMax(k, r, j, nullptr, nullptr);
      const double t1 = (std::fabs(c) * cj + std::fabs(b) * cr) / std::fabs(det);
      const double t2 = (std::fabs(b) * cj + std::fabs(a) * cr) / std::fabs(det);
      if (std::max(t1, t2) * u <= 1.0)
      {
        swapIndex(j, k);
        if (r == k)
          r = j;
        swapIndex(r, k + 1);
        eliminate2(k);
        k += 2;
        done = true;
      }
    }
    if (done)
      continue;
    if (!all_summed)
      break;  // delay the rest
    // Bunch-Kaufman on column k of the remaining (fully summed) matrix
    constexpr double alpha = 0.6404;  // (1 + sqrt(17)) / 8
    double lambda = 0.0;
    int r = -1;
    for (int i = k + 1; i < nf; ++i)
      if (std::fabs(at(i, k)) > lambda)
      {
        lambda = std::fabs(at(i, k));
        r = i;
      }
    const double akk = std::fabs(at(k, k));
    if (lambda == 0.0)
    {
      if (akk == 0.0)
        return false;  // zero pivot: singular
      eliminate1(k);
      k += 1;
      continue;
    }
    if (akk >= alpha * lambda)
    {
      eliminate1(k);
      k += 1;
      continue;
    }
    const double sigma = columnMax(k, r, -1, nullptr, nullptr);
    if (akk * sigma >= alpha * lambda * lambda)
    {
      eliminate1(k);
      k += 1;
    }
    else if (std::fabs(at(r, r)) >= alpha * sigma)
    {
      swapIndex(r, k);
      eliminate1(k);
      k += 1;
    }
    else
    {
      swapIndex(r, k + 1);
      const double det = at(k, k) * at(k + 1, k + 1) - at(k + 1, k) * at(k + 1, k);
      if (det == 0.0)
        return false;
      eliminate2(k);
      k += 2;
    }
  }
  s.pivots = k;
  s.L.assign(F, F + static_cast<size_t>(nf) * k);
  const int m = nf - k;
  s.contribution.resize(static_cast<size_t>(m) * m);
  for (int q = 0; q < m; ++q)
    std::copy(&at(k + q, k + q), &at(k, k + q) + m, &s.contribution[static_cast<size_t>(q) * m + q]);
  s.delayed.assign(s.index.begin() + k, s.index.begin() + nfs);
  return true;
}

void MultifrontalLdl::solve(double* b) const
{
  // A x = b  <=>  (S A S) (S^-1 x) = S b
  for (int i = 0; i < n_; ++i)
    b[i] *= scale_[i];
  // each front works on its entries of b gathered into y (same operations, in the same order)
  size_t largest = 1;
  for (const Supernode& s : nodes_)
    largest = std::max(largest, s.index.size());
  std::vector<double> front_rhs(largest);
  double* const y = front_rhs.data();
  for (const Supernode& s : nodes_)
  {
    const int nf = static_cast<int>(s.index.size());
    const int* idx = s.index.data();
    for (int i = 0; i < nf; ++i)
      y[i] = b[idx[i]];
    for (int k = 0; k < s.pivots; ++k)
    {
      const double* Lk = &s.L[static_cast<size_t>(k) * nf];
      if (s.block[k] == 1)
      {
        const double x = y[k];
        if (x != 0.0)
          subtractScaled(y + k + 1, Lk + k + 1, x, nf - k - 1);
      }
      else
      {
        subtractScaled2(y + k + 2, Lk + k + 2, y[k], Lk + nf + k + 2, y[k + 1], nf - k - 2);
        ++k;
      }
    }
    for (int i = 0; i < nf; ++i)
      b[idx[i]] = y[i];
  }
  for (const Supernode& s : nodes_)
    for (int k = 0; k < s.pivots; ++k)
    {
      const int g = s.index[k];
      if (s.block[k] == 1)
        b[g] /= s.d[k];
      else
      {
        const int h = s.index[k + 1];
        const double a = s.d[k], c = s.d[k + 1], e = s.e[k], det = a * c - e * e;
        const double x1 = b[g], x2 = b[h];
        b[g] = (c * x1 - e * x2) / det;
        b[h] = (a * x2 - e * x1) / det;
        ++k;
      }
    }
  for (auto it = nodes_.rbegin(); it != nodes_.rend(); ++it)
  {
    const Supernode& s = *it;
    const int nf = static_cast<int>(s.index.size());
    const int* idx = s.index.data();
    for (int i = 0; i < nf; ++i)
      y[i] = b[idx[i]];
    for (int k = s.pivots - 1; k >= 0; --k)
    {
      const bool second = s.block[k] == 0;
      const int first = second ? k - 1 : k;
      const int below = first + (second ? 2 : 1);
      for (int c = first; c <= k; ++c)
      {
        const double* Lc = &s.L[static_cast<size_t>(c) * nf];
        double sum = 0.0;
        for (int i = below; i < nf; ++i)
          sum += Lc[i] * y[i];
        y[c] -= sum;
      }
      k = first;
    }
    for (int k = 0; k < s.pivots; ++k)
      b[idx[k]] = y[k];
  }
  for (int i = 0; i < n_; ++i)
    b[i] *= scale_[i];
}
}  // namespace uam_trajopt
