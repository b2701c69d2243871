#pragma once
/// \file JSON form of the reports scripts read (`helicam design --json`, later report.json).
/// Angles in degrees, lengths in mm, as the key names say.

#include <nlohmann/json.hpp>

#include "helicam/drive/design_summary.hpp"

namespace helicam::job {

nlohmann::json to_json(const drive::DesignSummary& summary);

}  // namespace helicam::job
