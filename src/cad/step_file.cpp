#include "helicam/cad/step_file.hpp"

#include <mutex>

#include <APIHeaderSection_MakeHeader.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <Interface_InterfaceModel.hxx>
#include <Interface_Static.hxx>
#include <STEPControl_Controller.hxx>
#include <STEPControl_Reader.hxx>
#include <STEPControl_Writer.hxx>
#include <StepBasic_Product.hxx>
#include <StepData_StepModel.hxx>
#include <TCollection_HAsciiString.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <fmt/format.h>

#include "helicam/core/atomic_file.hpp"
#include "helicam/core/error.hpp"
#include "occt_solid.hpp"

namespace helicam::cad {

namespace {

/// OCCT's translator settings live in process-wide statics: one translation at a time.
std::mutex& translator_mutex() {
  static std::mutex m;
  return m;
}

void set_static(const std::filesystem::path& path, const char* name, const char* value) {
  if (!Interface_Static::SetCVal(name, value)) {
    throw core::IoError(fmt::format("{}: cannot set the STEP translator option {} = {}", path.string(), name, value));
  }
}

}  // namespace

void write_step(const PartSolid& solid, const std::filesystem::path& path, const std::string& name) {
  if (name.empty()) {
    throw core::InvalidInput({{path.string(), "name", 0, 0, "", "the STEP product name must not be empty"}});
  }
  detail::silence_occt_messages();
  core::AtomicFile file(path);
  const std::lock_guard lock(translator_mutex());
  STEPControl_Controller::Init();
  set_static(path, "write.step.schema", "AP214IS");
  set_static(path, "write.step.unit", "MM");

  STEPControl_Writer writer;
  if (writer.Transfer(solid.impl().shape, STEPControl_AsIs) != IFSelect_RetDone) {
    throw core::IoError(fmt::format("{}: the STEP translator could not transfer the solid '{}'", path.string(), name));
  }
  // OCCT numbers the products it makes ("name 1", "name 2", ...); give the product exactly the part's name.
  const Handle(Interface_InterfaceModel) model = writer.Model();
  const Handle(TCollection_HAsciiString) product_name = new TCollection_HAsciiString(name.c_str());
  for (int i = 1; i <= model->NbEntities(); ++i) {
    const Handle(StepBasic_Product) product = Handle(StepBasic_Product)::DownCast(model->Value(i));
    if (product.IsNull()) continue;
    product->SetId(product_name);
    product->SetName(product_name);
  }
  APIHeaderSection_MakeHeader header(writer.Model());
  header.SetName(new TCollection_HAsciiString(name.c_str()));
  header.SetDescriptionValue(1, new TCollection_HAsciiString(("helicam part " + name).c_str()));
  header.SetOriginatingSystem(new TCollection_HAsciiString("helicam"));
  if (writer.Write(file.temp_path().c_str()) != IFSelect_RetDone) {
    throw core::IoError(fmt::format("{}: the STEP translator could not write the file", path.string()));
  }
  file.commit();
}

StepContents read_step(const std::filesystem::path& path, const SolidOptions& options) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw core::IoError(fmt::format("{}: no such STEP file", path.string()));
  }
  detail::silence_occt_messages();
  const std::lock_guard lock(translator_mutex());
  STEPControl_Reader reader;
  if (reader.ReadFile(path.c_str()) != IFSelect_RetDone) {
    throw core::IoError(fmt::format("{}: not a readable STEP file", path.string()));
  }
  reader.TransferRoots();
  const TopoDS_Shape shape = reader.OneShape();

  StepContents contents;
  const Handle(Interface_InterfaceModel) model = reader.Model();
  for (int i = 1; !model.IsNull() && i <= model->NbEntities(); ++i) {
    const Handle(StepBasic_Product) product = Handle(StepBasic_Product)::DownCast(model->Value(i));
    if (!product.IsNull() && !product->Name().IsNull()) {
      contents.product_name = product->Name()->ToCString();
      break;
    }
  }
  TopoDS_Shape first;
  for (TopExp_Explorer e(shape, TopAbs_SOLID); e.More(); e.Next()) {
    if (contents.solids++ == 0) first = e.Current();
  }
  if (first.IsNull()) throw core::IoError(fmt::format("{}: the STEP file holds no solid", path.string()));
  contents.report = detail::measure_shape(first, options.property_relative_tolerance);
  return contents;
}

}  // namespace helicam::cad
