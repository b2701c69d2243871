#pragma once
/// \file Job files (TOML): reading, key checking and validation into a design, with every problem
/// reported at once as a diagnostic naming the file, the key, its line, the value and what is allowed.

#include <filesystem>
#include <string>
#include <string_view>

#include "helicam/drive/drive_design.hpp"
#include "helicam/surface/part_faces.hpp"

namespace helicam::job {

/// A job after reading and validation.
struct Job {
  std::string source;          ///< the file name (or label) the job came from, as diagnostics print it
  drive::DriveDesign design;   ///< the validated design of table [design]
  surface::PartBodyOptions parts;  ///< table [parts]: body sizes, crest truncations, root clearances (defaults when absent)
};

/// Parses and validates job text. `source` names it in diagnostics. Throws core::InvalidInput listing every
/// problem (syntax, unknown keys, wrong types, missing keys, out-of-range values, inconsistent designs).
Job parse_job(std::string_view text, const std::string& source);

/// Reads and validates a job file. Throws core::IoError when it cannot be read, core::InvalidInput as parse_job.
Job read_job_file(const std::filesystem::path& path);

}  // namespace helicam::job
