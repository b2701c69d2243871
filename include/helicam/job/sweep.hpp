#pragma once
/// \file Parameter sweeps of a batch: `--sweep design.lambda=0.5:0.8:0.05` (a range, both ends included) or
/// `--sweep design.z_E=40,80,160` (a list). Several sweeps make a grid; the first varies slowest.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "helicam/job/job_file.hpp"

namespace helicam::job {

/// Most values one sweep, and one batch, may have: a typo in a step must not start a million jobs.
constexpr std::size_t kMaxBatchJobs = 10000;

/// One swept key and its values, as TOML text.
struct Sweep {
  std::string key;                  ///< a job-file key as overrides name it ("design.lambda")
  std::vector<std::string> values;  ///< "0.5", "0.55", ... (integers stay integers: "40")
};

/// Parses KEY=START:STOP:STEP (START <= STOP, STEP > 0, finite; the values are START + i STEP up to STOP within
/// 1e-9 of a step, printed with the decimals the spec uses) or KEY=V1,V2,... (TOML values; bare words are strings).
/// Throws core::InvalidInput naming "--sweep", the key and the spec.
Sweep parse_sweep(std::string_view spec);

/// One job of a batch: a job file and the overrides of its grid point.
struct BatchEntry {
  int index = 0;                       ///< 0-based position in the whole batch
  std::filesystem::path job_file;
  std::vector<KeyOverride> overrides;  ///< one per sweep, in sweep order
  std::string id;                      ///< its subfolder: "0003-d2-lambda=0.65"
};

/// Every job file crossed with every grid point, job files outermost. Throws core::InvalidInput when the batch
/// would exceed kMaxBatchJobs or has no job file.
std::vector<BatchEntry> expand_batch(const std::vector<std::filesystem::path>& job_files,
                                     const std::vector<Sweep>& sweeps);

/// A deterministic slice of a batch: shard `k` of `n` (1 <= k <= n) holds the entries with index % n == k - 1.
struct Shard {
  int k = 1;
  int n = 1;
};

/// Parses "K/N". Throws core::InvalidInput naming "--shard".
Shard parse_shard(std::string_view text);

/// The entries of one shard, in batch order.
std::vector<BatchEntry> shard_entries(const std::vector<BatchEntry>& entries, const Shard& shard);

}  // namespace helicam::job
