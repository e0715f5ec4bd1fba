#pragma once

#include <filesystem>

#include "bauvox/core/Progress.hpp"
#include "bauvox/core/Scene.hpp"

namespace bauvox::importers {

/// Loads the files a scene refers to: the building model (hidden parts marked invisible) and one
/// volume per layer. @throws FileError naming the file at fault.
SceneData loadSceneData(const Scene& scene, const ProgressCallback& progress = {});

/// readSceneFile + loadSceneData.
SceneData loadSceneFile(const std::filesystem::path& file, const ProgressCallback& progress = {});

}  // namespace bauvox::importers
