// The model's files: Load and Save, in OctoMap's .bt and .ot formats.
#include <octomap/OcTree.h>

#include <istream>
#include <iterator>
#include <memory>
#include <ostream>
#include <streambuf>
#include <string>
#include <string_view>
#include <utility>

#include "octomap_file.h"
#include "vantage/partial_model.h"

namespace vantage {
namespace {

// A read-only stream over bytes held elsewhere, so that OctoMap reads them without a copy.
class ViewBuffer : public std::streambuf {
 public:
  explicit ViewBuffer(std::string_view bytes) {
    char* begin = const_cast<char*>(bytes.data());  // only ever read
    setg(begin, begin, begin + bytes.size());
  }
};

}  // namespace

StatusOr<PartialModel> PartialModel::Load(std::istream& in, ModelFormat format,
                                          PartialModelConfig config) {
  const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return Status::InvalidArgument("model data could not be read");
  return Load(std::string_view(file), format, std::move(config));
}

StatusOr<PartialModel> PartialModel::Load(std::string_view file, ModelFormat format,
                                          PartialModelConfig config) {
  // OctoMap reads only what has been checked whole (octomap_file.h says why).
  StatusOr<OctomapFileHeader> header = ReadOctomapFileHeader(file, format);
  if (!header.ok()) return header.status();
  const std::string_view data = file.substr(header->data_offset);
  VANTAGE_RETURN_IF_ERROR(CheckOctomapNodes(data, format, header->size));
  auto tree = std::make_unique<octomap::OcTree>(header->resolution);
  if (header->size > 0) {
    ViewBuffer buffer(data);
    std::istream nodes(&buffer);
    if (format == ModelFormat::kBinary) {
      tree->readBinaryData(nodes);
    } else {
      tree->readData(nodes);
    }
    if (!nodes || tree->size() != header->size) {
      return Status::Internal("OctoMap read a checked model file differently");
    }
  }
  config.resolution = tree->getResolution();
  VANTAGE_RETURN_IF_ERROR(ValidateModelConfig(config));
  PartialModel model(config, std::move(tree));
  model.workspace_reached_ = true;  // the file's voxels are measurements
  return model;
}

Status PartialModel::Save(std::ostream& out, ModelFormat format) const {
  // The header OctoMap's writeBinaryConst and write put before the nodes, written here because
  // Debian's liboctomap prints " done." to stderr after writeBinaryConst: a server's log must hold
  // its own lines only. The nodes are OctoMap's own writers' (ReadOctomapFileHeader reads both).
  out << (format == ModelFormat::kBinary ? "# Octomap OcTree binary file" : "# Octomap OcTree file")
      << "\n# (feel free to add / change comments, but leave the first line as it is!)\n#\n"
      << "id " << tree_->getTreeType() << "\n"
      << "size " << tree_->size() << "\n"
      << "res " << tree_->getResolution() << "\n"
      << "data\n";
  if (format == ModelFormat::kBinary) {
    tree_->writeBinaryData(out);
  } else {
    tree_->writeData(out);
  }
  if (!out) return Status::Internal("writing the model failed");
  return Status::Ok();
}

}  // namespace vantage
