#include "helicam/job/sweep.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <optional>

#include <fmt/format.h>

#include "helicam/core/error.hpp"

namespace helicam::job {

namespace {

[[noreturn]] void bad_sweep(std::string_view spec, const std::string& key, std::string message) {
  throw core::InvalidInput({{"--sweep", key, 0, 0, std::string(spec), std::move(message)}});
}

std::vector<std::string> split(std::string_view text, char by) {
  std::vector<std::string> parts;
  for (std::size_t begin = 0;;) {
    const std::size_t at = text.find(by, begin);
    parts.emplace_back(text.substr(begin, at == std::string_view::npos ? std::string_view::npos : at - begin));
    if (at == std::string_view::npos) return parts;
    begin = at + 1;
  }
}

/// The number a range bound is, when it is one.
std::optional<double> number(const std::string& text) {
  double v = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

/// Decimals written after the point ("0.05" -> 2, "40" -> 0); exponents count as many as they need.
int decimals(const std::string& text) {
  const std::size_t e = text.find_first_of("eE");
  const std::string mantissa = text.substr(0, e);
  const std::size_t dot = mantissa.find('.');
  int d = dot == std::string::npos ? 0 : static_cast<int>(mantissa.size() - dot - 1);
  if (e != std::string::npos) d -= std::atoi(text.c_str() + e + 1);
  return std::max(0, d);
}

bool integral(const std::string& text) { return text.find_first_of(".eE") == std::string::npos; }

std::string leaf(const std::string& key) { return key.substr(key.rfind('.') + 1); }

/// The characters a folder name keeps; others become '_'.
std::string folder_part(const std::string& text) {
  std::string out = text;
  for (char& c : out) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' ||
                      c == '_' || c == '-' || c == '=';
    if (!keep) c = '_';
  }
  return out;
}

}  // namespace

Sweep parse_sweep(std::string_view spec) {
  const std::size_t eq = spec.find('=');
  if (eq == std::string_view::npos || eq == 0 || eq + 1 == spec.size()) {
    bad_sweep(spec, "", "expected KEY=START:STOP:STEP or KEY=V1,V2,..., e.g. design.lambda=0.5:0.8:0.05");
  }
  Sweep sweep;
  sweep.key = std::string(spec.substr(0, eq));
  const std::string_view values = spec.substr(eq + 1);
  if (values.find(':') != std::string_view::npos) {
    const std::vector<std::string> range = split(values, ':');
    if (range.size() != 3) bad_sweep(spec, sweep.key, "a range is START:STOP:STEP (three numbers)");
    const auto start = number(range[0]);
    const auto stop = number(range[1]);
    const auto step = number(range[2]);
    if (!start || !stop || !step) bad_sweep(spec, sweep.key, "START, STOP and STEP must be finite numbers");
    if (!(*step > 0.0)) bad_sweep(spec, sweep.key, "STEP must be > 0");
    if (*stop < *start) {
      bad_sweep(spec, sweep.key, fmt::format("STOP {} is below START {}; allowed: START <= STOP", range[1], range[0]));
    }
    const double span = (*stop - *start) / *step;
    if (span + 1.0 > static_cast<double>(kMaxBatchJobs)) {
      bad_sweep(spec, sweep.key, fmt::format("{} values; allowed: at most {}", std::floor(span + 1e-9) + 1, kMaxBatchJobs));
    }
    const auto count = static_cast<std::size_t>(std::floor(span + 1e-9)) + 1;
    const bool integers = integral(range[0]) && integral(range[1]) && integral(range[2]);
    const int digits = std::max({decimals(range[0]), decimals(range[1]), decimals(range[2])});
    for (std::size_t i = 0; i < count; ++i) {
      const double v = *start + static_cast<double>(i) * *step;
      if (integers) {
        sweep.values.push_back(fmt::format("{}", static_cast<long long>(std::llround(v))));
      } else {
        std::string text = fmt::format("{:.{}f}", v, std::max(1, digits));
        while (text.size() > 2 && text.back() == '0' && text[text.size() - 2] != '.') text.pop_back();
        sweep.values.push_back(text);
      }
    }
  } else {
    for (std::string v : split(values, ',')) {
      if (v.empty()) bad_sweep(spec, sweep.key, "an empty value in the list");
      const bool word = !number(v) && v != "true" && v != "false" && v.front() != '"';
      sweep.values.push_back(word ? "\"" + v + "\"" : v);
    }
    if (sweep.values.size() > kMaxBatchJobs) {
      bad_sweep(spec, sweep.key, fmt::format("{} values; allowed: at most {}", sweep.values.size(), kMaxBatchJobs));
    }
  }
  return sweep;
}

std::vector<BatchEntry> expand_batch(const std::vector<std::filesystem::path>& job_files,
                                     const std::vector<Sweep>& sweeps) {
  if (job_files.empty()) throw core::InvalidInput({{"", "job", 0, 0, "", "a batch needs at least one job file"}});
  double total = static_cast<double>(job_files.size());
  for (const Sweep& s : sweeps) total *= static_cast<double>(s.values.size());
  if (total > static_cast<double>(kMaxBatchJobs)) {
    throw core::InvalidInput({{"--sweep", "", 0, 0, "",
                               fmt::format("the batch has {} jobs; allowed: at most {}", total, kMaxBatchJobs)}});
  }
  std::size_t points = 1;
  for (const Sweep& s : sweeps) points *= s.values.size();
  std::vector<BatchEntry> entries;
  for (const auto& file : job_files) {
    for (std::size_t p = 0; p < points; ++p) {
      BatchEntry e;
      e.index = static_cast<int>(entries.size());
      e.job_file = file;
      e.id = fmt::format("{:04d}-{}", e.index, folder_part(file.stem().string()));
      std::size_t rest = p;
      std::size_t stride = points;
      for (const Sweep& s : sweeps) {  // the first sweep varies slowest
        stride /= s.values.size();
        const std::string& value = s.values[rest / stride];
        rest %= stride;
        e.overrides.push_back({s.key, value, "--sweep"});
        std::string shown = value;
        if (shown.size() >= 2 && shown.front() == '"') shown = shown.substr(1, shown.size() - 2);
        e.id += "-" + folder_part(leaf(s.key) + "=" + shown);
      }
      entries.push_back(std::move(e));
    }
  }
  return entries;
}

Shard parse_shard(std::string_view text) {
  const std::vector<std::string> parts = split(text, '/');
  int k = 0;
  int n = 0;
  const auto read = [](const std::string& s, int& v) {
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    return ec == std::errc() && end == s.data() + s.size() && !s.empty();
  };
  if (parts.size() != 2 || !read(parts[0], k) || !read(parts[1], n) || n < 1 || k < 1 || k > n) {
    throw core::InvalidInput({{"--shard", "", 0, 0, std::string(text),
                               "expected K/N with 1 <= K <= N, e.g. 2/4 (Slurm: $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT with --array=1-N)"}});
  }
  return {k, n};
}

std::vector<BatchEntry> shard_entries(const std::vector<BatchEntry>& entries, const Shard& shard) {
  std::vector<BatchEntry> out;
  for (const BatchEntry& e : entries) {
    if (e.index % shard.n == shard.k - 1) out.push_back(e);
  }
  return out;
}

}  // namespace helicam::job
