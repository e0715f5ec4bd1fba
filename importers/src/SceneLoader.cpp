#include "bauvox/importers/SceneLoader.hpp"

#include <array>
#include <cmath>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "Importers.hpp"
#include "bauvox/core/DerivedLayers.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/LayerResolution.hpp"
#include "bauvox/core/MessageText.hpp"
#include "bauvox/core/SceneJson.hpp"
#include "bauvox/core/SizeLimits.hpp"
#include "bauvox/importers/MeshImporter.hpp"
#include "bauvox/importers/ReaderProcess.hpp"
#include "bauvox/importers/VdbFile.hpp"
#include "bauvox/importers/VolumeReader.hpp"
#include "bauvox/registration/ControlPointRegistration.hpp"
#include "bauvox/registration/RegistrationError.hpp"
#include "reader/ReaderJobs.hpp"

namespace bauvox::importers {

bool keepsOnlyAsBricks(const VdbGridShape& shape) noexcept {
    if (shape.timeSteps != 1) return false;
    // Sides come from OpenVDB's 32-bit coordinates, so the product can pass 2^64: compare in double.
    const double boxVoxels = static_cast<double>(shape.dims[0]) * static_cast<double>(shape.dims[1]) * static_cast<double>(shape.dims[2]);
    const double denseBytes = boxVoxels * static_cast<double>(scalarSize(shape.scalarType));
    if (denseBytes > static_cast<double>(volumeMemoryLimit())) return true;
    return boxVoxels > static_cast<double>(kSparseGridMinimumVoxels) &&
           static_cast<double>(shape.activeVoxels) * static_cast<double>(kSparseGridActiveRatio) < boxVoxels;
}

namespace {

/// Contours whose step puts more than schema::kMaxContourLevels levels across the contour layer's
/// value range (its transfer-function domain) are refused: lines closer than a voxel are noise.
void checkContourSteps(const SceneData& data) {
    const auto& layers = data.scene.volumes;
    for (std::size_t i = 0; i < layers.size(); ++i) {
        if (!layers[i].contours) continue;
        const ContourSettings& c = *layers[i].contours;
        const std::string& sourceName = c.layer.empty() ? layers[i].name : c.layer;
        std::size_t j = 0;
        while (j < layers.size() && layers[j].name != sourceName) ++j;
        if (j == layers.size()) throw SceneError("volumes[" + std::to_string(i) + "].contours.layer", "unknown layer " + quoteForMessage(sourceName));
        const std::array<double, 2> range = resolveLayer(data, j).valueRange;
        const double levels = (range[1] - range[0]) / c.step;
        if (levels > schema::kMaxContourLevels) {
            std::ostringstream why;
            why << "a step of " << c.step << " puts " << std::llround(levels) << " levels across the value range [" << range[0] << ", "
                << range[1] << "] of layer " << quoteForMessage(sourceName) << " (at most " << schema::kMaxContourLevels
                << "; a step of at least " << (range[1] - range[0]) / schema::kMaxContourLevels << ")";
            throw SceneError("volumes[" + std::to_string(i) + "].contours.step", why.str());
        }
    }
}

}  // namespace

namespace detail {

LayerGrid readVdbLayerGrid(const std::filesystem::path& file, const VdbReadOptions& options) {
    if (keepsOnlyAsBricks(vdbGridShape(file, options))) return {nullptr, readVdbBricked(file, options)};
    return {readVolume(file, {.grid = options.grid, .timeStep = options.timeStep, .progress = options.progress}), nullptr};
}

}  // namespace detail

LayerGrid readLayerGrid(const std::filesystem::path& file, const std::string& grid, const ProgressCallback& progress) {
    if (findVolumeImporter(file) == &detail::vdbImporter()) {
        const VdbReadOptions vdb{.grid = grid, .timeStep = std::nullopt, .progress = progress};
        // OpenVDB trusts the lengths a file claims: the look at the shape and the read both run in
        // one reader process when reads go there.
        return readsInReaderProcess() ? detail::readVdbLayerGridInReader(file, vdb) : detail::readVdbLayerGrid(file, vdb);
    }
    return {readVolume(file, {.grid = grid, .timeStep = std::nullopt, .progress = progress}), nullptr};
}

SceneData loadSceneData(const Scene& scene, const ProgressCallback& progress) {
    SceneData data;
    data.scene = scene;
    const double steps = 1.0 + static_cast<double>(scene.volumes.size());
    if (scene.model) {
        Mesh mesh = loadMesh(scene.model->file, {.upAxis = std::nullopt, .progress = {}});
        for (MeshPart& part : mesh.parts) {
            if (partMatchesAny(part, scene.model->hiddenParts)) part.visible = false;
        }
        data.mesh = std::make_shared<const Mesh>(std::move(mesh));
    }
    reportProgress(progress, 1.0 / steps, "loading");
    for (std::size_t i = 0; i < scene.volumes.size(); ++i) {
        const VolumeLayer& layer = scene.volumes[i];
        if (layer.derived()) {
            // Evaluated below, once every file layer is loaded.
            data.volumes.push_back(nullptr);
            data.bricks.push_back(nullptr);
            data.placements.push_back(std::nullopt);
            continue;
        }
        // The layer's read fills its share of the bar, and cancelling stops it mid-file.
        const ProgressCallback layerProgress = [&](double f, std::string_view) {
            return !progress || progress((static_cast<double>(i + 1) + f) / steps, "loading");
        };
        LayerGrid grid = readLayerGrid(layer.file, layer.grid, layerProgress);
        const std::shared_ptr<const Volume> volume = std::move(grid.volume);
        const std::shared_ptr<const BrickedVolume> bricks = std::move(grid.bricks);
        const std::size_t stepCount = bricks ? 1 : volume->timeStepCount();
        if (layer.time.frozenStep && *layer.time.frozenStep >= stepCount) {
            throw FileError(layer.file, "layer " + quoteForMessage(layer.name) + " is frozen at time step " +
                                            std::to_string(*layer.time.frozenStep) + " but the volume has " +
                                            std::to_string(stepCount));
        }
        std::optional<glm::dmat4> placement;
        if (layer.registration) {
            // The control points place the volume in place of the file's own transform (which
            // stays as read: resolveLayer applies the placement).
            try {
                placement = registration::estimateLocalToBuilding(*layer.registration);
            } catch (const registration::RegistrationError& e) {
                throw SceneError("volumes[" + std::to_string(i) + "].registration", e.what());
            }
        }
        data.volumes.push_back(std::move(volume));
        data.bricks.push_back(std::move(bricks));
        data.placements.push_back(placement);
        reportProgress(progress, static_cast<double>(i + 2) / steps, "loading");
    }
    evaluateDerivedLayers(data);
    checkContourSteps(data);
    return data;
}

SceneData loadSceneFile(const std::filesystem::path& file, const ProgressCallback& progress) {
    Scene scene = readSceneFile(file);
    try {
        return loadSceneData(scene, progress);
    } catch (const SceneError& e) {
        throw FileError(file, e.what());
    }
}

}  // namespace bauvox::importers
