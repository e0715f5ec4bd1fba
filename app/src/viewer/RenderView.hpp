#pragma once

#include <limits>

#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include <QElapsedTimer>
#include <QOpenGLWidget>
#include <QPoint>
#include <QTimer>

#include "bauvox/core/Animation.hpp"
#include "bauvox/core/Camera.hpp"
#include "bauvox/core/Image.hpp"
#include "bauvox/render/FrameSetup.hpp"
#include "viewer/ValueProbe.hpp"

namespace bauvox::render {
class GlRenderer;
}

class QPainter;
class QOpenGLFramebufferObject;

namespace bauvox::app {

class SceneDocument;

/// The 3D perspective view: draws the document's scene with the render library's GlRenderer in
/// this widget's OpenGL 4.5 core context (the renderer draws into its own framebuffer, which is
/// blitted into the widget's), and turns mouse and keys into navigation:
///
/// - left drag orbits, middle drag pans, right drag and the wheel zoom;
/// - X, Y, Z look along that axis (twice: from the other side); Home resets the view;
/// - Ctrl + left drag turns the light (an overlay shows its direction while Ctrl is held);
/// - Shift + left drag turns the first clip plane, Shift + middle drag slides it, Shift + X/Y/Z
///   aligns it with an axis (twice: flipped), Shift + R resets it (an outline shows it while Shift
///   is held); the first Shift + drag makes a plane if the scene has none.
///
/// While the user drags (the view or a panel's slider) frames are drawn at reduced quality: the
/// resolution and the number of samples per ray both divided by a factor chosen from the last
/// full-quality frame time, so interaction stays near kInteractiveFrameMs; the full-quality frame
/// follows once things are still (VoluViz's "reduced" option).
///
/// The full-quality frame is drawn progressively: in horizontal bands from the top, one band per
/// paint, each sized from the last full frame's time so that a paint stays near
/// kProgressiveBandMs and mouse, keys and panels are served between bands; until a band is drawn
/// its rows keep the previous (reduced) picture. Paints that change nothing the renderer sees
/// (the Ctrl/Shift overlays, a grab) show the finished frame again without rendering.
class RenderView : public QOpenGLWidget {
    Q_OBJECT
public:
    /// Frame time aimed at while interacting, in milliseconds.
    static constexpr double kInteractiveFrameMs = 60.0;
    /// Rendering time aimed at per band of the progressive full-quality frame, in milliseconds.
    static constexpr double kProgressiveBandMs = 80.0;

    explicit RenderView(SceneDocument& document, QWidget* parent = nullptr);
    ~RenderView() override;

    /// The camera the view shows: the scene's, or the automatic framing when the scene has none.
    Camera currentCamera() const;
    /// Shows @p state (one frame of the scene's animation: camera, scene time, layer opacities, as
    /// applyFrameState sets them) instead of the document's camera and time, without changing the
    /// document, at reduced quality like an interaction; nullopt shows the document again (the
    /// camera the user had). The animation preview drives it.
    void setAnimationFrame(std::optional<FrameState> state);
    /// The frame set by setAnimationFrame, or nullopt.
    const std::optional<FrameState>& animationFrame() const noexcept { return animationFrame_; }
    /// The camera drawn: the animation frame's while one is shown, else currentCamera().
    Camera shownCamera() const { return animationFrame_ ? animationFrame_->camera : currentCamera(); }
    /// The view saved with the scene when it was opened (or framing everything when it had none).
    void resetView();
    /// Frames the model and every visible loaded layer (from the default direction).
    void viewAll();
    /// Frames layer @p index from the current view direction; false while it is not loaded.
    bool frameLayer(std::size_t index);
    /// Looks at @p box (building frame) from the current direction; false for an empty box.
    bool frameBox(const Box3& box);
    /// Looks along axis 0/1/2 (x/y/z); again: from the opposite side.
    void viewAlongAxis(int axis);

    /// Clip plane tools on the scene's first clip plane (made facing the camera if there is none).
    void alignClipPlane(int axis);
    void resetClipPlane();

    /// The axis triad in the corner (on by default; tests compare the bare image).
    void setAxesShown(bool shown);
    bool axesShown() const noexcept { return axesShown_; }

    /// Playback: the scene time the next frame will show (while the time bar plays), so each frame
    /// prefetches the next step's textures (GlRenderer::prefetch); NaN: none (stopped).
    void setUpcomingTime(double time);

    /// Reduced quality while interacting (on by default).
    void setReducedWhileInteracting(bool on);
    bool reducedWhileInteracting() const noexcept { return reducedWhileInteracting_; }

    /// Progressive full-quality frames (on by default); off draws each full frame in one paint.
    void setProgressive(bool on);
    bool progressive() const noexcept { return progressive_; }
    /// The rendering time aimed at per band (default kProgressiveBandMs; tests make it small).
    void setBandTargetMs(double ms);
    /// Bands the current (or last) progressive frame is drawn in.
    int bandCount() const noexcept { return bandCount_; }

    /// The widget's framebuffer with the full-quality frame complete: the remaining bands of a
    /// progressive frame are drawn at once. For snapshots of the window and tests.
    QImage grabCompleteFrame();

    /// Renders the scene at @p width x @p height at full quality into an image (the snapshot),
    /// independent of the widget's size. @throws Error if the renderer is unavailable or fails.
    Image renderImage(int width, int height);

    /// The last frame's duration in milliseconds (a progressive frame: all its bands' rendering),
    /// and whether the view now shows the complete full-quality frame.
    double lastFrameMs() const noexcept { return lastFrameMs_; }
    bool lastFrameFullQuality() const noexcept { return lastFrameFull_; }
    /// The GPU memory budget of brick pools in bytes (`bauvox view --gpu-memory`), over the scene's
    /// render.gpu_memory_mb and the driver's report; nullopt: those. Bricks beyond it stream: a
    /// frame that drew stand-ins is shown and drawn again once the bricks it wanted are uploaded.
    void setGpuMemoryOverride(std::optional<std::uint64_t> bytes);
    /// Full-resolution frames shown that drew stand-ins for bricks still streaming (for tests).
    int streamedFrames() const noexcept { return streamedFrames_; }
    /// True while frames are drawn at reduced quality (an interaction and a moment after it).
    bool isInteracting() const noexcept { return interacting_ && reducedWhileInteracting_; }
    /// Number of frames drawn since creation (tests wait on it).
    int frameCount() const noexcept { return frameCount_; }
    /// Why the last frame could not be drawn (shown in the view as well), or empty.
    const QString& renderError() const noexcept { return renderError_; }

    /// The values under window position @p pos (logical pixels, origin top-left). The part (and
    /// its point) comes from the GL frame's part-id targets where gpuPickAt() answers, else from
    /// the CPU pick (ReferenceRenderer::pickPart).
    std::optional<ValueProbe::Result> probeAt(QPoint pos);

    /// What a click at window position @p pos selects, as the GL renderer drew it.
    struct GpuPick {
        /// The part (index into Mesh::parts), none where the click meets no part or a layer's
        /// boundary or cut lies in front of it.
        std::optional<std::size_t> part;
        /// Where the pixel's ray meets that part, building coordinates (set with `part`).
        std::optional<glm::dvec3> point;
        bool translucent = false;
    };
    /// The click's selection read back from the renderer's part-id targets (GlRenderer::partsAt),
    /// or nullopt where the renderer cannot answer for the scene shown: no GL renderer, a reduced
    /// or unfinished frame, or an image exported since the frame was drawn (until the view has
    /// drawn its frame again).
    std::optional<GpuPick> gpuPickAt(QPoint pos);

    /// Picking: the next left click in the view (without dragging) calls @p picked with what lies
    /// under it, instead of orbiting; Escape or another request cancels. @p prompt is shown in the view.
    void requestPick(const QString& prompt, std::function<void(const ValueProbe::Result&)> picked);
    void cancelPick();
    bool isPicking() const noexcept { return static_cast<bool>(pick_); }

signals:
    /// A frame was drawn; @p fullQuality false while interacting.
    void frameRendered(double milliseconds, bool fullQuality, int reduction);
    /// The text describing the values under the mouse cursor changed (empty: cursor left).
    void probeTextChanged(const QString& text);
    /// A left click (not a drag, not while picking) on the model part @p part (index into
    /// Mesh::parts), or on no part (-1): the window selects it. A double click also frames it.
    void modelPartClicked(int part);

protected:
    void initializeGL() override;
    void paintGL() override;
    void resizeGL(int w, int h) override;
    void mousePressEvent(QMouseEvent* event) override;
    void mouseMoveEvent(QMouseEvent* event) override;
    void mouseReleaseEvent(QMouseEvent* event) override;
    void mouseDoubleClickEvent(QMouseEvent* event) override;
    void wheelEvent(QWheelEvent* event) override;
    void keyPressEvent(QKeyEvent* event) override;
    void keyReleaseEvent(QKeyEvent* event) override;
    void leaveEvent(QEvent* event) override;

private:
    enum class Drag { None, Orbit, Pan, Zoom, Light, TurnClip, SlideClip };

    /// Marks the start or continuation of an interaction: reduced frames until it has been still.
    void interacted();
    void paintOverlay(QPainter& painter, const render::FrameSetup& frame);
    void updateProbe();
    /// The model part a click at window position @p pos selects (probeAt's part: the nearest model
    /// surface, a translucent pane included), if the model's surface is there.
    std::optional<std::size_t> partAt(QPoint pos);
    /// The scene's bounds (model and loaded volumes), building coordinates.
    Box3 sceneBounds() const;
    int reductionFactor() const;
    /// Forgets the shown frame: the next paint renders (called whenever the scene, its data or
    /// the size change).
    void invalidateFrame();
    /// Draws the next band of the full-quality frame (or all remaining ones when @p complete)
    /// into the composite; true when the frame is complete. @throws Error from the renderer.
    bool renderBands(const render::FrameSetup& frame, bool complete, double& renderMs);
    /// Applies @p change to the first clip plane (made first if there is none), as one undo step
    /// per drag.
    void editClipPlane(const QString& text, const std::function<ClipPlane(const ClipPlane&)>& change, bool dragging);

    SceneDocument& document_;
    std::unique_ptr<render::GlRenderer> renderer_;
    QString renderError_;

    std::optional<Camera> framedCamera_;
    std::optional<FrameState> animationFrame_;
    std::optional<Camera> homeCamera_;

    Drag drag_ = Drag::None;
    QPoint lastMouse_;
    bool interacting_ = false;
    bool reducedWhileInteracting_ = true;
    double upcomingTime_ = std::numeric_limits<double>::quiet_NaN();
    bool axesShown_ = true;
    bool ctrlHeld_ = false;
    bool shiftHeld_ = false;
    QTimer stillTimer_;

    // The picture shown, kept apart from the widget's framebuffer so overlays can be redrawn over
    // it and a progressive frame can be finished band by band over the reduced one.
    std::unique_ptr<QOpenGLFramebufferObject> composite_;
    bool compositeComplete_ = false;  // holds the finished full-quality frame of the current scene
    bool bandsStreamed_ = false;      // a band of the frame in progress drew stand-ins for streaming bricks
    int streamedRedraws_ = 0;         // a complete frame drawn again while bricks streamed
    int streamedFrames_ = 0;
    std::string streamShortfall_;     // a band of the frame needed more bricks at once than the budget holds
    static constexpr int kMaxStreamedRedraws = 64;
    std::optional<std::uint64_t> gpuMemoryOverride_;
    bool progressive_ = true;
    double bandTargetMs_ = kProgressiveBandMs;
    int bandCount_ = 1;
    int nextBand_ = 0;                // next band of the frame in progress; 0: none in progress
    double progressMs_ = 0.0;         // rendering time of the bands drawn so far
    bool completeNextPaint_ = false;

    double lastFrameMs_ = 0.0;
    double lastFullFrameMs_ = 0.0;
    bool lastFrameFull_ = false;
    int frameCount_ = 0;

    /// The rays of the complete full-quality frame the renderer's targets hold (what gpuPickAt
    /// reads), and its size in device pixels; none while no such frame is there.
    std::optional<render::PixelRays> pickRays_;
    QSize pickFrameSize_;

    std::function<void(const ValueProbe::Result&)> pick_;
    QString pickPrompt_;
    QPoint pressPosition_;

    ValueProbe probe_;
    bool probeStale_ = true;
    QPoint probePos_{-1, -1};
    QTimer probeTimer_;
};

}  // namespace bauvox::app
