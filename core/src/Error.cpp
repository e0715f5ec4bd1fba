#include "bauvox/core/Error.hpp"

namespace bauvox {

FileError::FileError(const std::filesystem::path& file, const std::string& reason)
    : Error(file.string() + ": " + reason), file_(file), reason_(reason) {}

SceneError::SceneError(const std::string& jsonPath, const std::string& reason)
    : Error(jsonPath.empty() ? reason : jsonPath + ": " + reason),
      jsonPath_(jsonPath),
      reason_(reason) {}

}  // namespace bauvox
