#include <mutex>

#include <BRepCheck_Analyzer.hxx>
#include <BRepCheck_Shell.hxx>
#include <BRepGProp.hxx>
#include <BRep_Tool.hxx>
#include <GProp_GProps.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#include <TopAbs_ShapeEnum.hxx>
#include <TopExp.hxx>
#include <TopExp_Explorer.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Shell.hxx>

#include "occt_solid.hpp"

namespace helicam::cad::detail {

SolidReport measure_shape(const TopoDS_Shape& shape, double relative_tolerance) {
  SolidReport report;
  TopTools_IndexedMapOfShape faces;
  TopTools_IndexedMapOfShape edges;
  TopTools_IndexedMapOfShape vertices;
  TopTools_IndexedMapOfShape shells;
  TopExp::MapShapes(shape, TopAbs_FACE, faces);
  TopExp::MapShapes(shape, TopAbs_EDGE, edges);
  TopExp::MapShapes(shape, TopAbs_VERTEX, vertices);
  TopExp::MapShapes(shape, TopAbs_SHELL, shells);
  report.faces = faces.Extent();
  report.edges = edges.Extent();
  for (int i = 1; i <= edges.Extent(); ++i) {
    report.max_tolerance_mm = std::max(report.max_tolerance_mm, BRep_Tool::Tolerance(TopoDS::Edge(edges(i))));
  }
  for (int i = 1; i <= vertices.Extent(); ++i) {
    report.max_tolerance_mm = std::max(report.max_tolerance_mm, BRep_Tool::Tolerance(TopoDS::Vertex(vertices(i))));
  }

  const BRepCheck_Analyzer analyzer(shape);
  report.valid = analyzer.IsValid();
  if (shells.Extent() == 1) {
    const TopoDS_Shell& shell = TopoDS::Shell(shells(1));
    BRepCheck_Shell check(shell);
    report.closed = BRep_Tool::IsClosed(shell) && check.Closed() == BRepCheck_NoError;
  }

  GProp_GProps volume;
  BRepGProp::VolumeProperties(shape, volume, relative_tolerance, /*OnlyClosed=*/Standard_True);
  report.volume_mm3 = volume.Mass();
  GProp_GProps area;
  BRepGProp::SurfaceProperties(shape, area, relative_tolerance);
  report.area_mm2 = area.Mass();
  return report;
}

void silence_occt_messages() {
  static std::once_flag once;
  std::call_once(once, [] {
    Message::DefaultMessenger()->RemovePrinters(STANDARD_TYPE(Message_PrinterOStream));
  });
}

}  // namespace helicam::cad::detail
