#include <uam_vehicle_models/wind_turbulence.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "model_util.h"

namespace uam_vehicle_models {

namespace {

std::mt19937_64 seededEngine(std::uint64_t seed, std::uint64_t stream) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(stream), static_cast<std::uint32_t>(stream >> 32)};
  return std::mt19937_64(seq);
}

}  // namespace

void validate(const TurbulenceParams& p) {
  static const char* const kComponent[3] = {" (east)", " (north)", " (up)"};
  for (int c = 0; c < 3; ++c) {
    detail::requireFinite(std::string("bias_mps") + kComponent[c], p.bias_mps[c]);
    detail::requireNonNegative(std::string("sigma_mps") + kComponent[c], p.sigma_mps[c]);
    detail::requirePositive(std::string("tau_s") + kComponent[c], p.tau_s[c]);
  }
}

TurbulentWind::TurbulentWind(WindFieldPtr base, const TurbulenceParams& params, std::uint64_t stream)
    : base_(std::move(base)),
      params_(params),
      rng_(seededEngine(params.seed, stream)),
      time_s_(std::numeric_limits<double>::quiet_NaN()) {
  if (!base_) throw std::invalid_argument("turbulence: no base wind field");
  validate(params_);
}

const Eigen::Vector3d& TurbulentWind::advance(double t_s) {
  if (!std::isfinite(t_s)) throw std::invalid_argument("turbulence: sample time is not finite");
  if (std::isnan(time_s_)) {
    for (int c = 0; c < 3; ++c) gust_mps_[c] = params_.sigma_mps[c] * unit_normal_(rng_);
  } else {
    const double dt = t_s - time_s_;
    if (dt < 0.0) {
      std::ostringstream out;
      out << "turbulence: sample time " << t_s << " s is earlier than the previous one (" << time_s_ << " s)";
      throw std::invalid_argument(out.str());
    }
    if (dt > 0.0) {
      for (int c = 0; c < 3; ++c) {
        const double phi = std::exp(-dt / params_.tau_s[c]);
        gust_mps_[c] = phi * gust_mps_[c] + params_.sigma_mps[c] * std::sqrt(1.0 - phi * phi) * unit_normal_(rng_);
      }
    }
  }
  time_s_ = t_s;
  return gust_mps_;
}

Eigen::Vector3d TurbulentWind::sample(double x_m, double y_m, double h_m, double t_s) {
  const Eigen::Vector3d field = base_->windAt(x_m, y_m, h_m, t_s);
  return field + params_.bias_mps + advance(t_s);
}

}  // namespace uam_vehicle_models
