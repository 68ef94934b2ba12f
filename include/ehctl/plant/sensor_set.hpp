#pragma once
/// @file
/// What every plant's sensor model holds: its parameters, their validation status and
/// the noise generator (seeded, so a run is reproducible). The plant's class adds
/// `sample(...)`.

#include <cstdint>

#include "ehctl/core/random.hpp"
#include "ehctl/core/status.hpp"

namespace ehctl::plant {

template <class ParamsT>
class SensorSet {
 public:
  using Params = ParamsT;

  explicit SensorSet(const Params& params = Params{}, std::uint64_t seed = 1)
      : params_(params), status_(params.validate()), random_(seed) {}

  const Params& params() const { return params_; }
  Status status() const { return status_; }
  void reseed(std::uint64_t seed) { random_.reseed(seed); }

 protected:
  Params params_;
  Status status_;
  Random random_;
};

}  // namespace ehctl::plant
