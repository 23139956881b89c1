#include "sv_samples/step_export.h"

#include <APIHeaderSection_MakeHeader.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <Interface_Static.hxx>
#include <Quantity_Color.hxx>
#include <STEPCAFControl_Controller.hxx>
#include <STEPCAFControl_Writer.hxx>
#include <STEPControl_StepModelType.hxx>
#include <STEPControl_Writer.hxx>
#include <StepData_StepModel.hxx>
#include <TCollection_ExtendedString.hxx>
#include <TCollection_HAsciiString.hxx>
#include <TDF_Label.hxx>
#include <TDataStd_Name.hxx>
#include <TDocStd_Document.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_ColorTool.hxx>
#include <XCAFDoc_ColorType.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>

#include <stdexcept>

namespace sv::samples {
namespace {

Quantity_Color toQuantity(const Rgb& c) { return Quantity_Color(c.r, c.g, c.b, Quantity_TOC_sRGB); }

/// Closes the XCAF document however the writer leaves.
struct DocumentGuard {
  Handle(XCAFApp_Application) app;
  Handle(TDocStd_Document) doc;
  ~DocumentGuard() {
    if (!doc.IsNull() && doc->IsOpened()) app->Close(doc);
  }
};

}  // namespace

void writeStepFile(const std::string& path, const std::vector<StepObject>& objects) {
  // XCAF document: one free shape per object, with its name and colours
  DocumentGuard guard;
  guard.app = XCAFApp_Application::GetApplication();
  guard.app->NewDocument("MDTV-XCAF", guard.doc);
  const Handle(XCAFDoc_ShapeTool) shapes = XCAFDoc_DocumentTool::ShapeTool(guard.doc->Main());
  const Handle(XCAFDoc_ColorTool) colours = XCAFDoc_DocumentTool::ColorTool(guard.doc->Main());
  for (const StepObject& object : objects) {
    const TDF_Label label = shapes->AddShape(object.shape, Standard_False);
    if (label.IsNull()) throw std::runtime_error(path + ": cannot add object '" + object.name + "' to the document");
    TDataStd_Name::Set(label, TCollection_ExtendedString(object.name.c_str()));
    colours->SetColor(label, toQuantity(object.colour), XCAFDoc_ColorSurf);
    for (const FaceColour& fc : object.faceColours) {
      const TDF_Label faceLabel = shapes->AddSubShape(label, fc.face);
      if (faceLabel.IsNull()) throw std::runtime_error(path + ": a coloured face is not part of '" + object.name + "'");
      colours->SetColor(faceLabel, toQuantity(fc.colour), XCAFDoc_ColorSurf);
    }
  }

  // Writer: AP214, names and colours; the schema is read when the writer creates its model
  STEPCAFControl_Controller::Init();
  Interface_Static::SetCVal("write.step.schema", "AP214IS");
  STEPCAFControl_Writer writer;
  writer.SetColorMode(Standard_True);
  writer.SetNameMode(Standard_True);
  if (!writer.Transfer(guard.doc, STEPControl_AsIs)) throw std::runtime_error(path + ": STEP transfer failed");

  // Header: fixed time stamp and system, so the bytes do not depend on the day
  APIHeaderSection_MakeHeader header(writer.ChangeWriter().Model());
  header.SetTimeStamp(new TCollection_HAsciiString(kStepTimeStamp));
  header.SetOriginatingSystem(new TCollection_HAsciiString(kStepOriginatingSystem));

  if (writer.Write(path.c_str()) != IFSelect_RetDone) throw std::runtime_error(path + ": cannot write the STEP file");
}

}  // namespace sv::samples
