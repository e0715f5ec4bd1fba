#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "bauvox/core/Progress.hpp"
#include "bauvox/core/Scene.hpp"
#include "bauvox/importers/VdbFile.hpp"

namespace bauvox::importers {

/// The sparse-grid rule's thresholds: an OpenVDB grid spanning more than kSparseGridMinimumVoxels
/// voxels of which fewer than 1 in kSparseGridActiveRatio are active is kept only as bricks.
inline constexpr std::uint64_t kSparseGridMinimumVoxels = std::uint64_t{512} * 512 * 512;
inline constexpr std::uint64_t kSparseGridActiveRatio = 8;

/// The sparse-grid rule: a scene layer reading one OpenVDB grid (not a time series) of shape
/// @p shape is kept only as bricks (readVdbBricked, SceneData::bricks) when its dense box would
/// exceed the memory cap (volumeMemoryLimit), or when the box holds more than
/// kSparseGridMinimumVoxels voxels and fewer than 1 in kSparseGridActiveRatio of them are active.
/// Every other layer is read densely (a dense layer draws 1.6-5x faster: docs/performance.md).
bool keepsOnlyAsBricks(const VdbGridShape& shape) noexcept;

/// A scene layer's file as loaded: its dense volume, or (keepsOnlyAsBricks) its bricks; one is null.
struct LayerGrid {
    std::shared_ptr<const Volume> volume;
    std::shared_ptr<const BrickedVolume> bricks;
};

/// Reads grid @p grid of @p file for a scene layer: an OpenVDB grid the sparse-grid rule keeps as
/// bricks with readVdbBricked, every other volume with readVolume; both (and the look at the grid's
/// shape the rule needs) in one reader process when reads go there. @p progress sees the read
/// and may cancel it.
/// @throws FileError; LimitError-derived FileErrors when even the bricks exceed the memory cap;
///         Cancelled.
LayerGrid readLayerGrid(const std::filesystem::path& file, const std::string& grid, const ProgressCallback& progress = {});

/// Loads the files a scene refers to: the building model (hidden parts marked invisible) and one
/// volume per layer (or its bricks: keepsOnlyAsBricks). A layer with a `registration` gets the local -> building transform estimated
/// from its control points in SceneData::placements (used in place of the file's own, which is
/// kept as read).
/// @throws FileError naming the file at fault; SceneError naming the layer whose control points
///         cannot determine a transform (degenerate).
SceneData loadSceneData(const Scene& scene, const ProgressCallback& progress = {});

/// readSceneFile + loadSceneData.
SceneData loadSceneFile(const std::filesystem::path& file, const ProgressCallback& progress = {});

}  // namespace bauvox::importers
