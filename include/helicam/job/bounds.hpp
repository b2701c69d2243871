#pragma once
/// \file Upper (and lower) bounds of the numbers a job file, a toolpath file or the command line gives
/// (docs/job-file.md): physical sizes far beyond any real drive, tool or machine, so that a value that passes is one
/// the planner, the check and the controller can work with in bounded time and memory. Shared by the job reader,
/// the toolpath file reader and `helicam post`.

namespace helicam::job {

inline constexpr double kMaxDriveLength_mm = 10'000.0;  ///< drive radii, lift and part sizes: a drive 20 m across
inline constexpr double kMaxToolLength_mm = 1'000.0;    ///< tool and holder lengths and radii
inline constexpr double kMaxTravel_mm = 1'000.0;        ///< rapid clearance, retract: beyond any machine's travel
inline constexpr double kMinRampAngle_deg = 0.01;       ///< a roughing's ramp: at least this steep (bounded length)
inline constexpr double kMaxRampAngle_deg = 45.0;       ///< and no steeper (a ramp, not a plunge)
inline constexpr double kMaxLeadRadius_mm = 100.0;      ///< lead-in/out arcs
inline constexpr double kMaxBodyClearance_mm = 10.0;    ///< gap of the tool bodies to the part: the check looks at
                                                         ///< every mesh triangle that near each body piece
inline constexpr double kMinFeed_mm_per_min = 1.0;      ///< slowest feed: F > 0 in every dialect after rounding
inline constexpr double kMaxFeed_mm_per_min = 100'000.0;   ///< fastest cutting feed
inline constexpr double kMaxRapid_mm_per_min = 200'000.0;  ///< fastest rapid speed (time estimate)
inline constexpr double kMinSpindle_rpm = 1.0;
inline constexpr double kMaxSpindle_rpm = 100'000.0;
inline constexpr int kMaxToolNumber = 99'999;           ///< T and H words
inline constexpr double kMinPostTolerance_mm = 1e-6;    ///< tool-tip deviation where the post linearizes
inline constexpr double kMaxPostTolerance_mm = 1.0;
/// The path tolerance a controller is told: the words print 6 decimals, and 0 would mean "blend without limit" to
/// LinuxCNC; coarser than a tenth of a millimetre is no finishing path.
inline constexpr double kMinPathTolerance_mm = 1e-6;
inline constexpr double kMaxPathTolerance_mm = 0.1;
inline constexpr double kMaxAllowance_mm = 10.0;        ///< stock before finishing
inline constexpr double kMinStockAllowance_mm = 0.001;  ///< [[stock]] kind = "offset": allowance over every face
inline constexpr double kMaxStockAllowance_mm = 100.0;
inline constexpr double kMaxCell_mm = 1.0;              ///< simulation grid spacing
inline constexpr int kMaxHolderPieces = 64;             ///< pieces of a tool holder

}  // namespace helicam::job
