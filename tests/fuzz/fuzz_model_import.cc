// A model file as ImportModel loads it: the first byte picks the format (.bt or .ot), the rest is
// the file. Whatever the bytes, the load gives a model or an error, and a model it gives works.
#include <cstdint>
#include <sstream>
#include <string>
#include <string_view>

#include "vantage/partial_model.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const auto format =
      data[0] % 2 == 0 ? vantage::ModelFormat::kBinary : vantage::ModelFormat::kFull;
  const std::string_view file(reinterpret_cast<const char*>(data + 1), size - 1);
  vantage::StatusOr<vantage::PartialModel> model =
      vantage::PartialModel::Load(file, format, vantage::PartialModelConfig{});
  if (!model.ok()) return 0;
  // A model that loaded answers for itself and saves again.
  (void)model->Stats();
  (void)model->MemoryBytes();
  std::ostringstream saved;
  (void)model->Save(saved, format);
  return 0;
}
