#include "read_cad_model.h"

#include "occt_shapes.h"

#include "surfgrid/cad/repair_iges_columns.h"
#include "surfgrid/core/atomic_file.h"
#include "surfgrid/core/error.h"
#include "surfgrid/core/read_bytes.h"
#include "surfgrid/core/sha256.h"

#include <IGESControl_Reader.hxx>
#include <Interface_Check.hxx>
#include <Interface_InterfaceModel.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#include <STEPControl_Reader.hxx>
#include <ShapeFix_Shape.hxx>
#include <ShapeFix_Wire.hxx>
#include <Standard_Failure.hxx>
#include <TopExp.hxx>
#include <TopTools_IndexedMapOfShape.hxx>
#include <XSControl_WorkSession.hxx>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <mutex>
#include <thread>

namespace sg::cad {

std::string base_name(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

void silence_occt() {
  static std::once_flag once;
  std::call_once(once, [] {
    Message::DefaultMessenger()->RemovePrinters(STANDARD_TYPE(Message_PrinterOStream));
    // OpenCASCADE converts the file's length unit to this one on transfer (the default, set
    // explicitly so that no earlier caller's setting leaks in); import scales from mm itself.
    Interface_Static::SetCVal("xstep.cascade.unit", "MM");
  });
}

namespace {

[[noreturn]] void fail(const std::string& path, const std::string& reason) {
  throw_bad_input(path, "", reason);
}

// OpenCASCADE reads the file again by its path: only regular files.
std::string read_bytes(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0)
    fail(path, std::string("cannot open: ") + std::strerror(errno));
  if (S_ISDIR(st.st_mode)) fail(path, "is a directory, not an IGES or STEP file");
  if (!S_ISREG(st.st_mode)) fail(path, "is not a regular file");
  return read_file_bytes(path);
}

bool contains_nocase(const std::string& text, const std::string& upper_needle, size_t from) {
  auto it = std::search(text.begin() + long(std::min(from, text.size())), text.end(),
                        upper_needle.begin(), upper_needle.end(), [](char a, char b) {
                          return std::toupper(static_cast<unsigned char>(a)) == b;
                        });
  return it != text.end();
}

// A temporary copy for OCCT's IGES reader, which reads files only (no stream entry in 7.6).
class TemporaryFile {
public:
  explicit TemporaryFile(const std::string& text) {
    const char* dir = std::getenv("TMPDIR");
    std::string pattern = std::string(dir && *dir ? dir : "/tmp") + "/sg-import-XXXXXX.igs";
    std::vector<char> name(pattern.begin(), pattern.end());
    name.push_back('\0');
    const int fd = ::mkstemps(name.data(), 4);
    if (fd < 0) throw Error(ErrorKind::Output, pattern, "", "cannot create a temporary file");
    path_ = name.data();
    removed_on_signal_ = std::make_unique<RemovedOnSignal>(path_);
    size_t done = 0;
    while (done < text.size()) {
      const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
      if (n <= 0) {
        ::close(fd);
        ::unlink(path_.c_str());
        throw Error(ErrorKind::Output, path_, "", "cannot write a temporary file");
      }
      done += size_t(n);
    }
    ::close(fd);
  }
  ~TemporaryFile() { ::unlink(path_.c_str()); }
  const std::string& path() const { return path_; }

private:
  std::string path_;
  std::unique_ptr<RemovedOnSignal> removed_on_signal_;
};

// Entities whose reading failed, and the first message: the reports the reader recorded while
// parsing (the global one first). IFSelect_WorkSession::ModelCheckList gives the same list on
// every file of ../shared/cad but also re-runs each entity's semantic check, which found nothing
// more there and cost 5% of a bare read + transfer.
int count_failed_entities(XSControl_Reader& reader, std::string& first) {
  const Handle(Interface_InterfaceModel) model = reader.WS()->Model();
  if (model.IsNull()) return 0;
  int failed = 0;
  auto count = [&](const Handle(Interface_Check) & check, int number) {
    if (check.IsNull() || !check->HasFailed()) return;
    if (failed++ == 0 && check->NbFails() > 0)
      first = "entity " + std::to_string(number) + ": " + check->CFail(1);
  };
  count(model->GlobalCheck(), 0);
  for (int k = 1; k <= model->NbEntities(); ++k)
    if (model->IsErrorEntity(k) || model->IsReportEntity(k)) count(model->Check(k, true), k);
  return failed;
}

std::string describe_empty(const TopoDS_Shape& shape) {
  if (shape.IsNull()) return "no faces: nothing could be transferred from the file";
  TopTools_IndexedMapOfShape edges, vertices;
  TopExp::MapShapes(shape, TopAbs_EDGE, edges);
  TopExp::MapShapes(shape, TopAbs_VERTEX, vertices);
  if (edges.Extent() > 0)
    return "no faces: the file holds " + std::to_string(edges.Extent()) +
           " curves and no surfaces (a 2D drawing or wireframe; sg-import needs surfaces)";
  if (vertices.Extent() > 0)
    return "no faces: the file holds " + std::to_string(vertices.Extent()) + " points only";
  return "no faces: the transferred shape is empty";
}

} // namespace

CadModel read_cad_model(const std::string& path, bool heal, bool sew) {
  silence_occt();
  CadModel model;
  const std::string bytes = read_bytes(path);
  if (bytes.empty()) fail(path, "empty file");
  // The file's hash on a second thread while OpenCASCADE parses (joined before returning or
  // unwinding).
  struct Hasher {
    std::thread thread;
    ~Hasher() {
      if (thread.joinable()) thread.join();
    }
  } hasher;
  hasher.thread = std::thread([&model, &bytes] { model.sha256 = sha256_hex(bytes); });
  model.format = detect_cad_format(bytes);
  if (model.format == DetectedFormat::binary)
    fail(path, "binary data, not an IGES or STEP text file");
  if (model.format == DetectedFormat::unknown)
    fail(path, "not an IGES or STEP file (no ISO-10303-21 header and no IGES Start record)");

  std::unique_ptr<TemporaryFile> repaired;
  std::string read_path = path;
  if (model.format == DetectedFormat::step) {
    // A file cut short loses its last line; OCCT would read the front part without a word.
    const size_t tail = bytes.size() > 4096 ? bytes.size() - 4096 : 0;
    if (!contains_nocase(bytes, "END-ISO-10303-21", tail))
      fail(path, "truncated STEP file: no END-ISO-10303-21 line at the end");
    if (!contains_nocase(bytes, "DATA;", 0)) fail(path, "STEP file without a DATA section");
  } else if (iges_has_column65_data(bytes)) {
    if (auto text = repair_iges_columns(bytes)) {
      repaired = std::make_unique<TemporaryFile>(*text);
      read_path = repaired->path();
      model.warnings.push_back("parameter data run into column 65 of the P section (non-conforming "
                               "IGES writer); re-wrapped into columns 1-64 before reading");
    } else {
      model.warnings.push_back("parameter data run into column 65 of the P section and could not "
                               "be re-wrapped; faces may be lost");
    }
  }

  try {
    std::unique_ptr<XSControl_Reader> reader;
    if (model.format == DetectedFormat::step)
      reader = std::make_unique<STEPControl_Reader>();
    else
      reader = std::make_unique<IGESControl_Reader>();
    const IFSelect_ReturnStatus status = reader->ReadFile(read_path.c_str());
    if (status != IFSelect_RetDone)
      fail(path, std::string("OpenCASCADE cannot parse this ") +
                     (model.format == DetectedFormat::step ? "STEP" : "IGES") + " file");
    std::string first;
    model.entities_failed = count_failed_entities(*reader, first);
    if (model.entities_failed > 0)
      model.warnings.push_back(std::to_string(model.entities_failed) +
                               " entities failed the reader's checks (first: " + first +
                               "); importing the rest");
    reader->TransferRoots();
    model.shape = reader->OneShape();
  } catch (const Error&) {
    throw;
  } catch (const Standard_Failure& e) {
    fail(path, std::string("OpenCASCADE failed reading the file: ") + e.GetMessageString());
  }
  if (!model.shape.IsNull() && heal) {
    try {
      // Gaps up to kHealGapFraction of the model size are closed (vertices moved, lacking edges
      // added to wires); wider ones are left to the open-loop warnings of the import.
      const double size = shape_size(model.shape);
      Handle(ShapeFix_Shape) fix = new ShapeFix_Shape(model.shape);
      fix->SetPrecision(1e-7 * size);
      fix->SetMaxTolerance(kHealGapFraction * size);
      fix->FixWireTool()->FixLackingMode() = 1;
      fix->FixWireTool()->FixGaps3dMode() = 1;
      fix->FixWireTool()->FixGaps2dMode() = 1;
      fix->Perform();
      model.shape = fix->Shape();
    } catch (const Standard_Failure& e) {
      model.warnings.push_back(std::string("shape healing failed, using the shape as read: ") +
                               e.GetMessageString());
    }
  }
  if (!model.shape.IsNull() && sew) {
    try {
      const double tolerance = 1e-6 * shape_size(model.shape);
      int free_edges = 0;
      model.shape = sewn(model.shape, tolerance, &free_edges);
      if (free_edges > 0)
        model.warnings.push_back("sewing at " + std::to_string(tolerance) +
                                 " mm: " + std::to_string(free_edges) +
                                 " free edges remain (the model's boundary, or wider gaps)");
    } catch (const Standard_Failure& e) {
      model.warnings.push_back(std::string("sewing failed, using the shape unsewn: ") +
                               e.GetMessageString());
    }
  }
  hasher.thread.join();
  if (!model.shape.IsNull()) TopExp::MapShapes(model.shape, TopAbs_FACE, model.faces);
  if (model.faces.Extent() == 0) fail(path, describe_empty(model.shape));
  return model;
}

int bare_occt_face_count(const std::string& path, bool iges) {
  silence_occt();
  try {
    std::unique_ptr<XSControl_Reader> reader;
    if (iges)
      reader = std::make_unique<IGESControl_Reader>();
    else
      reader = std::make_unique<STEPControl_Reader>();
    if (reader->ReadFile(path.c_str()) != IFSelect_RetDone) return -1;
    reader->TransferRoots();
    const TopoDS_Shape shape = reader->OneShape();
    if (shape.IsNull()) return 0;
    TopTools_IndexedMapOfShape faces;
    TopExp::MapShapes(shape, TopAbs_FACE, faces);
    return faces.Extent();
  } catch (const Standard_Failure&) {
    return -1;
  }
}

} // namespace sg::cad
