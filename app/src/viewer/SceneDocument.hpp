#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <QObject>
#include <QString>
#include <QUndoStack>

#include "bauvox/core/BrickedVolume.hpp"
#include "bauvox/core/Mesh.hpp"
#include "bauvox/core/LayerResolution.hpp"
#include "bauvox/core/Scene.hpp"
#include "bauvox/core/Volume.hpp"

namespace bauvox::app {

/// Identifies one loaded volume: the file and the grid in it (as a layer names them).
struct VolumeKey {
    std::filesystem::path file;
    std::string grid;
    auto operator<=>(const VolumeKey&) const = default;
};

/// The key of @p layer's volume.
VolumeKey volumeKeyOf(const VolumeLayer& layer);

/// What the panels show of a loaded layer's grid, the same for a dense volume and for one kept only
/// as bricks (a sparse OpenVDB grid, importers::readLayerGrid), so they need not ask which.
struct LayerGridInfo {
    Dims3 dims{};
    glm::dvec3 spacing{1.0};
    ScalarType scalarType = ScalarType::Float32;
    std::string unit;
    std::size_t timeStepCount = 1;
    /// The grid's box in its own frame (metres).
    Box3 localBounds;
    /// Kept only as bricks (SceneDocument::layerBricks); the two counts below are then set.
    bool bricked = false;
    std::size_t storedBricks = 0;
    /// BrickedVolume::storedBytes: what the bricks hold in memory.
    std::uint64_t storedBytes = 0;
};

/// The scene being viewed and edited: the model the panels, the tree and the 3D view share.
///
/// Every parameter change goes through edit(), which records an undo step (consecutive changes of
/// the same control within a short time merge into one, so dragging a slider is one step). The
/// camera is part of the scene file but not of the undo history: moving the view is not an edit
/// one wants to undo, yet it marks the document modified so the view is not lost on close.
///
/// The files a scene refers to are loaded by the caller (in the background) and handed over with
/// addVolume()/addMesh(); the document keeps them by file for the session, so undoing and redoing
/// an import or a file change never reloads.
class SceneDocument : public QObject {
    Q_OBJECT
public:
    explicit SceneDocument(QObject* parent = nullptr);
    ~SceneDocument() override;

    const Scene& scene() const noexcept { return scene_; }
    /// The scene file, empty for a new scene that was never saved.
    const std::filesystem::path& filePath() const noexcept { return filePath_; }
    /// True when there are changes since the last load or save.
    bool isModified() const;
    QUndoStack* undoStack() noexcept { return &undo_; }

    /// Replaces everything by @p scene read from @p file (empty: a new scene); clears the undo
    /// history and the modified flag. Loaded files are kept only if the new scene uses them.
    void reset(Scene scene, std::filesystem::path file);

    /// Applies @p change to a copy of the scene and, if that differs, records it as one undo step
    /// named @p text. Calls with the same non-empty @p mergeKey less than a second apart merge into
    /// one step. @p interactive marks a change made while dragging (the view may render it at reduced
    /// quality). Returns true when the scene changed.
    bool edit(const QString& text, const std::function<void(Scene&)>& change, const QString& mergeKey = {},
              bool interactive = false);
    /// edit() on layer @p index (ignored if out of range).
    bool editLayer(std::size_t index, const QString& text, const std::function<void(VolumeLayer&)>& change,
                   const QString& mergeKey = {}, bool interactive = false);
    /// Ends merging: the next edit starts a new undo step even with the same key.
    void sealMerging() noexcept { lastMergeKey_.clear(); }

    /// Sets the camera without an undo step (see the class comment).
    void setCamera(const Camera& camera);

    /// Marks the document as having unsaved changes that no undo step holds (a scene restored from
    /// its autosave after a crash: closing it must ask).
    void markUnsaved();

    /// Writes the scene to @p file atomically and makes it the document's file.
    /// @throws FileError.
    void save(const std::filesystem::path& file);

    // ------------------------------------------------------------------ loaded data

    /// The loaded volume for @p key, or null.
    std::shared_ptr<const Volume> volume(const VolumeKey& key) const;
    /// The loaded bricks for @p key (a grid kept only as bricks), or null.
    std::shared_ptr<const BrickedVolume> bricks(const VolumeKey& key) const;
    /// The bricks of file layer @p index when its grid is kept only as bricks (layerVolume is null
    /// then), else null.
    std::shared_ptr<const BrickedVolume> layerBricks(std::size_t index) const;
    /// Layer @p index's grid as the panels show it (dense or bricks); nullopt while not loaded.
    std::optional<LayerGridInfo> layerGrid(std::size_t index) const;
    /// The finite value range of the time step layer @p index shows (dataRange, or the bricks'
    /// BrickedVolume::valueRange); NaN when it is not loaded or has no such step.
    ValueRange layerDataRange(std::size_t index) const;
    /// The loaded volume of layer @p index, or null (not loaded, failed, kept only as bricks
    /// (layerBricks), or no such layer). For a derived layer: its expression evaluated on its grid (evaluateDerivedLayers) once every file
    /// layer is loaded, cached until a layer's file, grid, placement or expression changes.
    std::shared_ptr<const Volume> layerVolume(std::size_t index) const;
    /// The file layer whose grid derived layer @p index was evaluated on (derivedGridSource), once
    /// layerVolume(index) holds its evaluation; nullopt for a file layer or one not evaluated.
    std::optional<std::size_t> derivedGridLayer(std::size_t index) const;
    /// Why layer @p index has no volume: its file failed to load, or its expression cannot be
    /// evaluated (an operand failed, a renamed operand); empty otherwise.
    QString layerError(std::size_t index) const;
    /// The loaded building model of the scene, or null.
    std::shared_ptr<const Mesh> mesh() const;
    /// The finite value range of time step @p step of @p volume (NaN when there is no such step;
    /// the volume caches it).
    ValueRange dataRange(const Volume& volume, std::size_t step) const;
    /// What layer @p index means as drawn (resolveLayer: value range, thresholds, placement, ...);
    /// nullopt when its volume is not loaded or has no such time step.
    std::optional<ResolvedLayer> resolvedLayer(std::size_t index) const;
    /// The transfer function's domain of layer @p index (resolvedLayer); the layer's own range, or
    /// [0, 1], when its volume is not loaded.
    std::array<double, 2> layerValueRange(std::size_t index) const;
    /// The time step layer @p index shows at the scene's time (resolveLayer; the earlier one while
    /// two are blended); 0 when its volume is not loaded.
    std::size_t layerTimeStep(std::size_t index) const;
    /// Where layer @p index's local frame sits in the building before its manual `transform`: the
    /// transform estimated from its control points when it has a registration that determines
    /// one, else the volume file's own. Identity when the volume is not loaded.
    glm::dmat4 layerLocalToBuilding(std::size_t index) const;
    /// Why layer @p index's control points determine no transform (too few, degenerate), or empty.
    QString registrationError(std::size_t index) const;

    /// The box around the model (its shown parts) and every loaded layer, building coordinates;
    /// empty when nothing is loaded.
    Box3 bounds() const;
    /// The box around the model's shown parts and the visible loaded layers: what "View all" frames.
    Box3 visibleBounds() const;
    /// Layer @p index's box in building coordinates (placed as drawn); nullopt while it is not loaded.
    std::optional<Box3> layerBounds(std::size_t index) const;
    /// Why loading @p key failed, or empty.
    QString volumeError(const VolumeKey& key) const;
    /// Why loading the model failed, or empty.
    QString meshError() const;

    /// Hands over a loaded volume / model (emits dataChanged).
    void addVolume(const VolumeKey& key, std::shared_ptr<const Volume> volume);
    /// Hands over a grid kept only as bricks (importers::readLayerGrid; emits dataChanged). It
    /// replaces a dense volume of the same key, as addVolume replaces bricks.
    void addBricks(const VolumeKey& key, std::shared_ptr<const BrickedVolume> bricks);
    void addMesh(const std::filesystem::path& file, std::shared_ptr<const Mesh> mesh);
    /// Records that loading failed, so it is reported instead of retried.
    void setVolumeError(const VolumeKey& key, const QString& error);
    void setMeshError(const std::filesystem::path& file, const QString& error);

    /// Volumes the scene names that are neither loaded nor failed.
    std::vector<VolumeKey> missingVolumes() const;
    /// The model file if the scene names one that is neither loaded nor failed.
    std::optional<std::filesystem::path> missingMesh() const;

    /// What the renderers draw: the scene with only the layers whose volumes are loaded (and whose
    /// time step exists), each with its value range resolved, and conditions only on kept layers.
    /// @p layerIndices (optional) receives the scene index of each kept layer.
    SceneData renderData(std::vector<std::size_t>* layerIndices = nullptr) const;

signals:
    /// reset() replaced the whole scene (a new, opened or reverted document); sceneChanged follows.
    void documentReset();
    /// The scene changed (an edit, undo/redo, reset, or the camera). @p interactive: during a drag.
    void sceneChanged(bool interactive);
    /// Only the camera changed (also followed by sceneChanged).
    void cameraChanged();
    /// A volume or the model finished loading (or failed).
    void dataChanged();
    /// The modified flag or the file changed.
    void modifiedChanged(bool modified);

private:
    friend class SceneEditCommand;
    void applyFromUndo(const Scene& scene);
    void emitModifiedIfChanged();

    Scene scene_;
    std::filesystem::path filePath_;
    QUndoStack undo_;
    bool cameraModified_ = false;
    /// markUnsaved() since the last reset or save.
    bool restoredUnsaved_ = false;
    bool lastModified_ = false;
    QString lastMergeKey_;
    bool mergeAllowed_ = false;
    std::chrono::steady_clock::time_point lastEditTime_{};

    std::map<VolumeKey, std::shared_ptr<const Volume>> volumes_;
    std::map<VolumeKey, std::shared_ptr<const BrickedVolume>> bricks_;
    std::map<VolumeKey, QString> volumeErrors_;
    /// The derived layers' evaluated volumes (or why they cannot be evaluated) for the scene's
    /// file layers and expressions as in derivedSignature_; recomputed when that changes.
    struct DerivedLayers {
        std::string signature;
        std::vector<std::shared_ptr<const Volume>> volumes;  // per scene layer; null for file layers
        QString error;
    };
    mutable DerivedLayers derived_;
    /// Counts the changes that can alter a derived layer: every scene edit, reset or undo and every
    /// volume loaded or failed (not the camera, which moves every frame of a drag).
    std::uint64_t contentRevision_ = 0;
    /// contentRevision_ when derived_ was last checked against its signature.
    mutable std::uint64_t derivedCheckedAt_ = ~std::uint64_t{0};
    /// Evaluates the derived layers if the file layers or expressions changed since the last time.
    const DerivedLayers& derivedLayers() const;
    std::map<std::filesystem::path, std::shared_ptr<const Mesh>> meshes_;
    std::map<std::filesystem::path, QString> meshErrors_;

    /// The control points' placement of layer @p index (nullopt: none, or they determine none).
    std::optional<glm::dmat4> registeredPlacement(std::size_t index) const;
};

}  // namespace bauvox::app
