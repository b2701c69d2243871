#pragma once
/// \file Inside the cad module only: the OCCT side of PartSolid and the helpers its writers share.

#include <TopoDS_Shape.hxx>

#include "helicam/cad/part_solid.hpp"

namespace helicam::cad {

struct PartSolid::Impl {
  TopoDS_Shape shape;  ///< a TopoDS_Solid
  SolidReport report;
};

namespace detail {

/// Faces, edges, validity, closedness, volume, area and tolerances of a solid (max_fit_error_mm left 0).
SolidReport measure_shape(const TopoDS_Shape& shape, double relative_tolerance);

/// Removes OCCT's default console printer from its default messenger, once per process, so that the
/// STEP translators and checkers never write to stdout. Process-wide: OCCT has one default messenger.
void silence_occt_messages();

}  // namespace detail
}  // namespace helicam::cad
