/// \file multifrontal_ldl.h
/// \brief Sparse symmetric indefinite LDL^T factorization for Ipopt's KKT systems.
///
/// Ipopt's only linear solver on this machine is MUMPS 5.5, whose fixed cost per call dominates
/// the small KKT systems of the collocation problems: an EHang KKT matrix (n = 2640, 18 k nonzeros)
/// needs 2e5 flops and MUMPS takes 1.9 ms to factorize it (about 0.1 GFlop/s), plus 0.36 ms per
/// solve. This is a lean multifrontal factorization in the manner of Duff and Reid's MA27
/// (ACM TOMS 9(3), 1983): a minimum-degree ordering that eliminates a constraint row only after
/// one of its variables, fundamental supernodes, dense fronts with threshold 1x1 / 2x2 pivoting
/// (pivots that fail the threshold are delayed to the parent front; the root front uses
/// Bunch-Kaufman), and the inertia from the block-diagonal D. Ipopt reaches it through its MA27
/// interface (ipopt_linear_solver.h).
#pragma once

#include <cstddef>
#include <vector>

namespace uam_trajopt
{
/// A = P L D L^T P^T of a sparse symmetric (possibly indefinite) matrix; L unit lower triangular,
/// D block diagonal with 1x1 and 2x2 blocks.
class MultifrontalLdl
{
public:
  enum class Status
  {
    Ok,        ///< factorized, every pivot nonzero
    Singular,  ///< a zero pivot remained (rank() < n): A is singular to working precision
  };

  /// The sparsity pattern: n x n, entries (row[k], col[k]) zero-based, from either triangle;
  /// duplicates are summed. The ordering is computed at the first factorize() (it uses which
  /// diagonal entries are zero there) and kept for every later one.
  void analyse(int n, const std::vector<int>& row, const std::vector<int>& col);

  /// Factorize with values[k] for pattern entry k. pivot_threshold u in (0, 0.5]: a 1x1 pivot
  /// a_jj needs |a_jj| >= u max_i |a_ij| in its front (smaller u: sparser, less stable).
  Status factorize(const double* values, double pivot_threshold);

  /// Solve A x = b in place (after a factorize() that returned Ok).
  void solve(double* rhs) const;

  int size() const { return n_; }
  int negativeEigenvalues() const { return negative_; }
  int rank() const { return rank_; }
  /// Pivots that failed the threshold in their own front and were eliminated in an ancestor.
  int delayedPivots() const { return delayed_; }
  /// 2x2 pivots of the last factorization.
  int twoByTwoPivots() const { return two_by_two_; }
  /// Largest front of the last factorization (rows).
  int largestFront() const { return largest_front_; }

private:
  struct Supernode
  {
    std::vector<int> columns;      ///< global indices eliminated here in the static ordering
    std::vector<int> static_rows;  ///< global indices of the front below the columns
    int parent = -1;
    std::vector<int> children;
    /// A pattern entry assembled here (owned by one of the columns).
    struct Entry
    {
      int value;   ///< index in the pattern (and in factorize()'s values)
      int row;     ///< its global row and column (for the scaling)
      int col;
      /// its place in the front's lower triangle (column major) when no child delays a pivot
      /// here: the columns, then the static rows
      int offset;
    };
    std::vector<Entry> entries;
    // numeric data of the last factorization
    std::vector<int> index;      ///< front indices in pivot order (pivots first)
    int pivots = 0;              ///< eliminated here
    std::vector<int> block;      ///< per pivot position: 1, 2 (first of a 2x2), 0 (second of one)
    std::vector<double> d;       ///< per pivot position: D(k,k)
    std::vector<double> e;       ///< per pivot position: D(k+1,k) at the first of a 2x2, else 0
    std::vector<double> L;       ///< front x pivots, column major (below each pivot block)
    std::vector<double> contribution;  ///< Schur complement passed to the parent (lower, col major)
    std::vector<int> delayed;          ///< fully-summed indices passed up uneliminated
  };

  void order(const double* values);
  void amalgamate(const std::vector<std::vector<int>>& structure, std::vector<int>& node_of);
  static constexpr std::size_t kAmalgamateColumns = 8;  ///< amalgamate(): nemin
  void equilibrate(const double* values);
  bool eliminateFront(Supernode& s, int nf, int nfs, bool all_summed, double u);

  int n_ = 0;
  std::vector<int> row_, col_;
  bool ordered_ = false;
  std::vector<Supernode> nodes_;
  std::vector<int> local_;  ///< global -> local index of the front being assembled (-1 if none)
  /// the pattern grouped by lower-triangle column j: entries [start[j], start[j+1]) with their
  /// row (>= j) and pattern index, and a buffer of their absolute values (equilibrate())
  std::vector<int> by_column_start_, by_column_row_, by_column_entry_;
  std::vector<double> by_column_abs_;
  std::vector<double> scale_;  ///< symmetric equilibration S of the last factorization
  std::vector<double> largest_;  ///< equilibrate(): the largest scaled entry of each row
  std::vector<double> front_;
  std::vector<int> relative_;  ///< a child's contribution rows in the parent's front
  std::vector<double> l1_, l2_;  ///< columns of L being formed
  int negative_ = 0, rank_ = 0, delayed_ = 0, two_by_two_ = 0, largest_front_ = 0;
};
}  // namespace uam_trajopt
