#pragma once

#include <filesystem>

#include "bauvox/core/Progress.hpp"
#include "bauvox/core/Scene.hpp"

namespace bauvox::importers {

/// Loads the files a scene refers to: the building model (hidden parts marked invisible) and one
/// volume per layer. A layer with a `registration` gets the local -> building transform estimated
/// from its control points in SceneData::placements (used in place of the file's own, which is
/// kept as read).
/// @throws FileError naming the file at fault; SceneError naming the layer whose control points
///         cannot determine a transform (degenerate).
SceneData loadSceneData(const Scene& scene, const ProgressCallback& progress = {});

/// readSceneFile + loadSceneData.
SceneData loadSceneFile(const std::filesystem::path& file, const ProgressCallback& progress = {});

}  // namespace bauvox::importers
