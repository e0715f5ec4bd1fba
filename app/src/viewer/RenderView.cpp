#include "viewer/RenderView.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <QKeyEvent>
#include <QMouseEvent>
#include <QOpenGLContext>
#include <QOpenGLExtraFunctions>
#include <QOpenGLFramebufferObject>
#include <QPainter>
#include <QWheelEvent>

#include <glm/geometric.hpp>

#include "bauvox/core/Error.hpp"
#include "bauvox/render/GlRenderer.hpp"
#include "viewer/CameraNavigator.hpp"
#include "viewer/ClipPlaneTools.hpp"
#include "viewer/SceneDocument.hpp"

namespace bauvox::app {

namespace {

/// Radians of orbit per pixel dragged.
constexpr double kOrbitPerPixel = 0.008;
/// Degrees the light turns per pixel dragged.
constexpr double kLightDegreesPerPixel = 0.5;
/// How long the view must be still before the full-quality frame is drawn.
constexpr int kStillMilliseconds = 250;

}  // namespace

RenderView::RenderView(SceneDocument& document, QWidget* parent) : QOpenGLWidget(parent), document_(document) {
    setFocusPolicy(Qt::StrongFocus);
    setMouseTracking(true);
    setMinimumSize(160, 120);
    stillTimer_.setSingleShot(true);
    stillTimer_.setInterval(kStillMilliseconds);
    connect(&stillTimer_, &QTimer::timeout, this, [this] {
        if (drag_ != Drag::None) {
            stillTimer_.start();  // still holding the mouse: stay reduced until released
            return;
        }
        interacting_ = false;
        update();
    });
    probeTimer_.setSingleShot(true);
    probeTimer_.setInterval(40);
    connect(&probeTimer_, &QTimer::timeout, this, &RenderView::updateProbe);

    connect(&document_, &SceneDocument::sceneChanged, this, [this](bool interactive) {
        if (interactive) interacted();
        invalidateFrame();
        probeStale_ = true;
        // The values under a resting cursor change with the scene: read them again.
        if (probePos_.x() >= 0 && drag_ == Drag::None) probeTimer_.start();
        update();
    });
    connect(&document_, &SceneDocument::dataChanged, this, [this] {
        invalidateFrame();
        probeStale_ = true;
        framedCamera_.reset();
        update();
    });
    connect(&document_, &SceneDocument::documentReset, this, [this] {
        homeCamera_ = document_.scene().camera;
        framedCamera_.reset();
        invalidateFrame();
    });
    homeCamera_ = document_.scene().camera;
}

RenderView::~RenderView() {
    // The renderer's GL objects belong to this widget's context.
    if (renderer_ || composite_) {
        makeCurrent();
        renderer_.reset();
        composite_.reset();
        doneCurrent();
    }
}

void RenderView::initializeGL() {
    try {
        const QSurfaceFormat f = context()->format();
        if (f.majorVersion() < 4 || (f.majorVersion() == 4 && f.minorVersion() < 5)) {
            throw Error("the view needs OpenGL 4.5, the display offers " + std::to_string(f.majorVersion()) + "." +
                        std::to_string(f.minorVersion()));
        }
        renderer_ = std::make_unique<render::GlRenderer>();
        // Interactive frames sample coarser levels (coarsenForInteraction), except in software GL,
        // where mip-mapped sampling made the reduced frames slower (docs/performance.md).
        renderer_->setLevelOfDetail(!renderer_->softwareRasterizer());
        renderError_.clear();
    } catch (const Error& e) {
        renderer_.reset();
        renderError_ = QString::fromStdString(e.what());
    }
}

Box3 RenderView::sceneBounds() const { return document_.bounds(); }

Camera RenderView::currentCamera() const {
    if (document_.scene().camera) return *document_.scene().camera;
    if (framedCamera_) return *framedCamera_;
    // The framing prepareFrame chooses; hidden layers make it independent of their modes.
    SceneData sceneData = document_.renderData();
    for (VolumeLayer& layer : sceneData.scene.volumes) layer.visible = false;
    return render::prepareFrame(sceneData, std::max(1, width()), std::max(1, height())).camera;
}

void RenderView::setAnimationFrame(std::optional<FrameState> state) {
    animationFrame_ = std::move(state);
    // Frames follow each other at the animation's rate: reduced quality, as while dragging.
    if (animationFrame_) interacted();
    invalidateFrame();
    update();
}

void RenderView::resetView() {
    if (homeCamera_) {
        document_.setCamera(*homeCamera_);
    } else {
        viewAll();
    }
}

void RenderView::viewAll() {
    // The automatic framing prepareFrame chooses, over the model and the visible layers only.
    SceneData sceneData = document_.renderData();
    SceneData shown;
    shown.scene = sceneData.scene;
    shown.scene.volumes.clear();
    shown.scene.camera.reset();
    shown.mesh = sceneData.mesh;
    for (std::size_t i = 0; i < sceneData.scene.volumes.size(); ++i) {
        if (!sceneData.scene.volumes[i].visible) continue;
        shown.scene.volumes.push_back(sceneData.scene.volumes[i]);
        shown.scene.volumes.back().visible = false;  // only their boxes count, not their modes
        shown.scene.volumes.back().conditions.clear();
        shown.volumes.push_back(sceneData.volumes[i]);
        shown.bricks.push_back(i < sceneData.bricks.size() ? sceneData.bricks[i] : nullptr);
        shown.placements.push_back(i < sceneData.placements.size() ? sceneData.placements[i] : std::nullopt);
    }
    Camera framed = render::prepareFrame(shown, std::max(1, width()), std::max(1, height())).camera;
    if (document_.scene().camera) framed.fovYDegrees = document_.scene().camera->fovYDegrees;
    document_.setCamera(navigation::fitClipPlanes(framed, sceneBounds()));
}

bool RenderView::frameLayer(std::size_t index) {
    const auto box = document_.layerBounds(index);
    return box && frameBox(*box);
}

bool RenderView::frameBox(const Box3& box) {
    if (box.empty()) return false;
    const Camera current = currentCamera();
    const double aspect = static_cast<double>(std::max(1, width())) / static_cast<double>(std::max(1, height()));
    const Camera framed = Camera::framing(box, current.target - current.position, current.fovYDegrees, aspect);
    document_.setCamera(navigation::fitClipPlanes(framed, sceneBounds()));
    return true;
}

void RenderView::viewAlongAxis(int axis) {
    document_.setCamera(navigation::fitClipPlanes(navigation::alongAxis(currentCamera(), axis), sceneBounds()));
}

void RenderView::setReducedWhileInteracting(bool on) {
    reducedWhileInteracting_ = on;
    update();
}

void RenderView::setAxesShown(bool shown) {
    axesShown_ = shown;
    update();
}

void RenderView::interacted() {
    interacting_ = true;
    stillTimer_.start();
}

int RenderView::reductionFactor() const {
    // Pixels fall with the square of the factor and samples per ray linearly: the cube root of the
    // wanted speed-up. The first frames (nothing measured yet) use 2.
    if (lastFullFrameMs_ <= 0.0) return 2;
    const double speedUp = lastFullFrameMs_ / kInteractiveFrameMs;
    return std::clamp(static_cast<int>(std::ceil(std::cbrt(speedUp))), 1, 8);
}

void RenderView::invalidateFrame() {
    compositeComplete_ = false;
    nextBand_ = 0;
    pickRays_.reset();
}

void RenderView::resizeGL(int, int) { invalidateFrame(); }

void RenderView::setProgressive(bool on) {
    progressive_ = on;
    invalidateFrame();
    update();
}

void RenderView::setBandTargetMs(double ms) { bandTargetMs_ = std::max(1.0, ms); }

void RenderView::setGpuMemoryOverride(std::optional<std::uint64_t> bytes) {
    gpuMemoryOverride_ = bytes;
    invalidateFrame();
    update();
}

QImage RenderView::grabCompleteFrame() {
    completeNextPaint_ = true;
    QImage image = grabFramebuffer();  // paints (all remaining bands) before it reads
    completeNextPaint_ = false;
    return image;
}

bool RenderView::renderBands(const render::FrameSetup& frame, bool complete, double& renderMs) {
    const int w = frame.width;
    const int h = frame.height;
    if (nextBand_ == 0) {
        // A new frame: as many bands as the last full frame took band times (a guess of four
        // before anything was measured).
        const double estimate = lastFullFrameMs_ > 0.0 ? lastFullFrameMs_ : 4.0 * bandTargetMs_;
        bandCount_ = progressive_ ? std::clamp(static_cast<int>(std::ceil(estimate / bandTargetMs_)), 1, std::clamp(h, 1, 64)) : 1;
        progressMs_ = 0.0;
        bandsStreamed_ = false;
        streamShortfall_.clear();
    }
    QOpenGLExtraFunctions* gl = context()->extraFunctions();
    do {
        // Band k covers the k-th n-th of the rows from the top (GL rows count from the bottom).
        const int top = h - h * nextBand_ / bandCount_;
        const int bottom = h - h * (nextBand_ + 1) / bandCount_;
        const auto start = std::chrono::steady_clock::now();
        renderer_->renderRows(frame, bottom, top - bottom);
        bandsStreamed_ = bandsStreamed_ || !renderer_->lastStreaming().exact;
        if (streamShortfall_.empty()) streamShortfall_ = renderer_->lastStreaming().shortfall;
        gl->glFinish();  // honest band times (the band count depends on them)
        progressMs_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        gl->glBindFramebuffer(GL_READ_FRAMEBUFFER, renderer_->resultFramebuffer());
        gl->glBindFramebuffer(GL_DRAW_FRAMEBUFFER, composite_->handle());
        gl->glBlitFramebuffer(0, bottom, w, top, 0, bottom, w, top, GL_COLOR_BUFFER_BIT, GL_NEAREST);
        ++nextBand_;
    } while (complete && nextBand_ < bandCount_);
    renderMs = progressMs_;
    if (nextBand_ < bandCount_) return false;
    nextBand_ = 0;
    // A band drew stand-ins for bricks still streaming (their uploads are done now): a complete
    // frame (a screenshot) is drawn again until exact; otherwise paintGL shows it and paints again.
    if (complete && bandsStreamed_ && streamShortfall_.empty() && ++streamedRedraws_ < kMaxStreamedRedraws) {
        return renderBands(frame, complete, renderMs);
    }
    pickRays_ = frame.rays;
    pickFrameSize_ = QSize(w, h);
    return true;
}

void RenderView::setUpcomingTime(double time) { upcomingTime_ = time; }

void RenderView::paintGL() {
    QOpenGLExtraFunctions* gl = context()->extraFunctions();
    const qreal dpr = devicePixelRatioF();
    const int w = std::max(1, static_cast<int>(std::lround(width() * dpr)));
    const int h = std::max(1, static_cast<int>(std::lround(height() * dpr)));
    const glm::dvec3 background = document_.scene().render.background;
    const int factor = interacting_ && reducedWhileInteracting_ ? reductionFactor() : 1;

    // The renderer's GL calls run inside native painting, so QPainter knows to restore its own
    // state before the overlay is drawn.
    QPainter painter(this);
    painter.beginNativePainting();
    std::optional<render::FrameSetup> frame;
    bool complete = false;    // the composite holds the finished full-quality frame
    double renderMs = -1.0;   // rendering time of what this paint finished; < 0: nothing
    if (renderer_) {
        try {
            if (!composite_ || composite_->size() != QSize(w, h)) {
                composite_ = std::make_unique<QOpenGLFramebufferObject>(w, h);
                gl->glBindFramebuffer(GL_FRAMEBUFFER, composite_->handle());
                gl->glClearColor(static_cast<float>(background.r), static_cast<float>(background.g),
                                 static_cast<float>(background.b), 1.0f);
                gl->glClear(GL_COLOR_BUFFER_BIT);
                invalidateFrame();
            }
            const std::optional<int> sceneBudget = document_.scene().render.gpuMemoryMb;
            renderer_->setGpuMemoryBudget(gpuMemoryOverride_ ? *gpuMemoryOverride_
                                          : sceneBudget       ? static_cast<std::uint64_t>(*sceneBudget) * 1024 * 1024
                                                              : renderer_->driverGpuMemoryBudget());
            SceneData sceneData = document_.renderData();
            if (animationFrame_) applyFrameState(*animationFrame_, sceneData.scene);
            frame = render::prepareFrame(sceneData, std::max(1, w / factor), std::max(1, h / factor));
            if (!sceneData.scene.camera) framedCamera_ = frame->camera;
            if (factor > 1) {
                // Interacting: the whole reduced frame at once, stretched over the view, with a
                // longer step (clouds keep their opacity) through coarser levels of the volumes.
                render::coarsenForInteraction(*frame, factor);
                const auto start = std::chrono::steady_clock::now();
                renderer_->render(*frame);
                gl->glFinish();
                renderMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
                gl->glBindFramebuffer(GL_READ_FRAMEBUFFER, renderer_->resultFramebuffer());
                gl->glBindFramebuffer(GL_DRAW_FRAMEBUFFER, composite_->handle());
                gl->glBlitFramebuffer(0, 0, frame->width, frame->height, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_LINEAR);
                invalidateFrame();
            } else if (compositeComplete_) {
                complete = true;  // nothing the renderer sees changed: show the frame again
            } else {
                complete = renderBands(*frame, completeNextPaint_, renderMs);
                // A frame that drew stand-ins is shown, and drawn again with the bricks it wanted
                // (unless it needs more than the budget holds, or keeps needing others: then it stays).
                if (complete && bandsStreamed_) ++streamedFrames_;
                const bool again = complete && bandsStreamed_ && streamShortfall_.empty() && ++streamedRedraws_ < kMaxStreamedRedraws;
                if (complete && !again) streamedRedraws_ = 0;
                complete = complete && !again;
                compositeComplete_ = complete;
                // The next band (or the frame again) after the events that queued up meanwhile.
                if (!complete) QTimer::singleShot(0, this, [this] { update(); });
            }
            // The renderer uploads tightly packed rows; Qt's own uploads (glyphs) expect GL's default.
            gl->glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
            gl->glPixelStorei(GL_PACK_ALIGNMENT, 4);
            gl->glBindFramebuffer(GL_READ_FRAMEBUFFER, composite_->handle());
            gl->glBindFramebuffer(GL_DRAW_FRAMEBUFFER, defaultFramebufferObject());
            gl->glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
            if (std::isfinite(upcomingTime_)) {
                // Playing: start the next step's textures now, so its frame does not wait for them.
                sceneData.scene.time.current = upcomingTime_;
                render::FrameSetup next = render::prepareFrame(sceneData, frame->width, frame->height);
                renderer_->prefetch(next);
                gl->glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
            }
            renderError_.clear();
            if (!streamShortfall_.empty()) renderError_ = QString::fromStdString(streamShortfall_ + " (the view shows stand-ins)");
        } catch (const Error& e) {
            frame.reset();
            invalidateFrame();
            renderError_ = QString::fromStdString(e.what());
        }
    }
    gl->glBindFramebuffer(GL_FRAMEBUFFER, defaultFramebufferObject());
    gl->glViewport(0, 0, w, h);
    if (!frame) {
        gl->glClearColor(static_cast<float>(background.r), static_cast<float>(background.g),
                         static_cast<float>(background.b), 1.0f);
        gl->glClear(GL_COLOR_BUFFER_BIT);
    }
    painter.endNativePainting();

    lastFrameFull_ = frame && complete;
    if (renderMs >= 0.0) {
        lastFrameMs_ = renderMs;
        if (complete) lastFullFrameMs_ = renderMs;
    }
    ++frameCount_;
    paintOverlay(painter, frame ? *frame : render::FrameSetup{});
    if (renderMs >= 0.0 && (factor > 1 || complete)) emit frameRendered(renderMs, complete, factor);
}

void RenderView::paintOverlay(QPainter& p, const render::FrameSetup& frame) {
    p.setRenderHint(QPainter::Antialiasing);
    const glm::dvec3 bg = document_.scene().render.background;
    const bool darkBackground = 0.299 * bg.r + 0.587 * bg.g + 0.114 * bg.b < 0.5;
    const QColor ink = darkBackground ? QColor(230, 230, 230) : QColor(40, 40, 40);

    if (!renderError_.isEmpty()) {
        p.setPen(QColor(180, 20, 20));
        p.drawText(rect().adjusted(12, 12, -12, -12), Qt::AlignCenter | Qt::TextWordWrap, renderError_);
        return;
    }

    const glm::dvec3 forward = glm::dvec3(frame.rays.forward);
    const glm::dvec3 right = glm::dvec3(frame.rays.right);
    const glm::dvec3 up = glm::dvec3(frame.rays.up);
    if (axesShown_) {
        // Axis triad, bottom left: the building axes as the camera sees them.
        const QPointF origin(40, height() - 40);
        const double length = 24.0;
        const char* names[3] = {"X", "Y", "Z"};
        const QColor colours[3] = {QColor(200, 40, 40), QColor(30, 150, 40), QColor(40, 70, 210)};
        for (int axis = 0; axis < 3; ++axis) {
            glm::dvec3 a(0.0);
            a[axis] = 1.0;
            const QPointF tip = origin + QPointF(glm::dot(a, right), -glm::dot(a, up)) * length;
            p.setPen(QPen(colours[axis], 2.0));
            p.drawLine(origin, tip);
            p.drawText(tip + QPointF(glm::dot(a, right) * 9.0 - 4.0, -glm::dot(a, up) * 9.0 + 5.0), names[axis]);
        }
    }

    if (pick_) {
        const QRectF band(0, height() - 30, width(), 24);
        p.fillRect(band, QColor(255, 255, 255, 200));
        p.setPen(QColor(20, 20, 20));
        p.drawText(band, Qt::AlignCenter, pickPrompt_ + tr("  (Esc: cancel)"));
    }

    // The first clip plane, while Shift is held or it is being moved: its outline across the scene.
    const auto& planes = document_.scene().clipping.planes;
    if ((shiftHeld_ || drag_ == Drag::TurnClip || drag_ == Drag::SlideClip) && !planes.empty()) {
        const auto polygon = clip_tools::sectionPolygon(planes.front(), sceneBounds());
        QPolygonF outline;
        for (const glm::dvec3& corner : polygon) {
            const glm::vec4 clip = frame.viewProjection * glm::vec4(glm::vec3(corner), 1.0f);
            if (clip.w <= 1e-6f) continue;
            outline << QPointF((clip.x / clip.w * 0.5 + 0.5) * width(), (0.5 - clip.y / clip.w * 0.5) * height());
        }
        if (outline.size() >= 3) {
            p.setPen(QPen(QColor(230, 120, 20), 2.0, Qt::DashLine));
            p.setBrush(QColor(230, 120, 20, planes.front().enabled ? 40 : 15));
            p.drawPolygon(outline);
        }
        p.setPen(ink);
        p.drawText(QRectF(0, 8, width(), 20), Qt::AlignHCenter,
                   tr("clip plane: Shift + drag turns, Shift + middle drag slides, Shift + X/Y/Z aligns"));
    }

    // The light, while Ctrl is held or the light is being turned: a sun on a sphere around the view's
    // centre, its position the light's direction as the camera sees it (grey when behind).
    if (ctrlHeld_ || drag_ == Drag::Light) {
        const Light& light = document_.scene().light;
        const glm::dvec3 d = light.headlight ? -forward : glm::normalize(light.direction);
        const QPointF centre(width() / 2.0, height() / 2.0);
        const double radius = std::min(width(), height()) * 0.35;
        p.setPen(QPen(ink, 1.0, Qt::DashLine));
        p.setBrush(Qt::NoBrush);
        p.drawEllipse(centre, radius, radius);
        const QPointF sun = centre + QPointF(glm::dot(d, right), -glm::dot(d, up)) * radius;
        const bool front = glm::dot(d, forward) < 0.0;
        p.setPen(QPen(ink, 1.5));
        p.drawLine(centre, sun);
        p.setBrush(front ? QColor(255, 200, 40) : QColor(150, 150, 150));
        p.drawEllipse(sun, 9.0, 9.0);
        p.setPen(ink);
        p.drawText(QRectF(centre.x() - 200, centre.y() + radius + 6, 400, 20), Qt::AlignCenter,
                   light.headlight ? tr("headlight (the light sits at the camera)") : tr("light: Ctrl + drag to turn it"));
    }
}

void RenderView::requestPick(const QString& prompt, std::function<void(const ValueProbe::Result&)> picked) {
    pick_ = std::move(picked);
    pickPrompt_ = prompt;
    setCursor(Qt::CrossCursor);
    setFocus();
    update();
}

void RenderView::cancelPick() {
    pick_ = nullptr;
    pickPrompt_.clear();
    unsetCursor();
    update();
}

void RenderView::mousePressEvent(QMouseEvent* event) {
    lastMouse_ = event->position().toPoint();
    pressPosition_ = lastMouse_;
    const bool shift = (event->modifiers() & Qt::ShiftModifier) != 0;
    if (event->button() == Qt::LeftButton && (event->modifiers() & Qt::ControlModifier)) {
        drag_ = Drag::Light;
    } else if (shift && event->button() == Qt::LeftButton) {
        drag_ = Drag::TurnClip;
    } else if (shift && event->button() == Qt::MiddleButton) {
        drag_ = Drag::SlideClip;
    } else if (event->button() == Qt::LeftButton) {
        drag_ = Drag::Orbit;
    } else if (event->button() == Qt::MiddleButton) {
        drag_ = Drag::Pan;
    } else if (event->button() == Qt::RightButton) {
        drag_ = Drag::Zoom;
    }
    if (drag_ != Drag::None) interacted();
    event->accept();
}

void RenderView::mouseMoveEvent(QMouseEvent* event) {
    const QPoint pos = event->position().toPoint();
    const QPoint delta = pos - lastMouse_;
    lastMouse_ = pos;
    if (drag_ == Drag::None) {
        probePos_ = pos;
        probeTimer_.start();
        return;
    }
    if (delta.isNull()) return;
    interacted();
    const double h = std::max(1, height());
    switch (drag_) {
        case Drag::Orbit:
            document_.setCamera(navigation::fitClipPlanes(
                navigation::orbit(currentCamera(), -delta.x() * kOrbitPerPixel, delta.y() * kOrbitPerPixel), sceneBounds()));
            break;
        case Drag::Pan:
            document_.setCamera(navigation::fitClipPlanes(navigation::pan(currentCamera(), delta.x() / h, delta.y() / h),
                                                          sceneBounds()));
            break;
        case Drag::Zoom:
            document_.setCamera(
                navigation::fitClipPlanes(navigation::zoom(currentCamera(), std::exp(delta.y() * 0.005)), sceneBounds()));
            break;
        case Drag::Light: {
            double azimuth = 0.0, elevation = 0.0;
            navigation::anglesFromDirection(document_.scene().light.direction, azimuth, elevation);
            azimuth -= delta.x() * kLightDegreesPerPixel;
            elevation = std::clamp(elevation - delta.y() * kLightDegreesPerPixel, -89.0, 89.0);
            const glm::dvec3 direction = navigation::directionFromAngles(azimuth, elevation);
            document_.edit(
                tr("Turn the light"),
                [&](Scene& s) {
                    s.light.direction = direction;
                    s.light.headlight = false;
                },
                QStringLiteral("light-direction"), true);
            break;
        }
        case Drag::TurnClip:
            editClipPlane(tr("Turn the clip plane"), [&](const ClipPlane& p) {
                return clip_tools::turn(p, -delta.x() * kOrbitPerPixel, -delta.y() * kOrbitPerPixel, currentCamera(), sceneBounds());
            }, true);
            break;
        case Drag::SlideClip: {
            const Box3 bounds = sceneBounds();
            const double size = bounds.empty() ? 1.0 : glm::length(bounds.size());
            editClipPlane(tr("Slide the clip plane"), [&](const ClipPlane& p) { return clip_tools::slide(p, -delta.y() / h * size); }, true);
            break;
        }
        case Drag::None: break;
    }
    event->accept();
}

void RenderView::editClipPlane(const QString& text, const std::function<ClipPlane(const ClipPlane&)>& change, bool dragging) {
    const Box3 bounds = sceneBounds();
    const Camera camera = currentCamera();
    document_.edit(
        text,
        [&](Scene& s) {
            if (s.clipping.planes.empty()) s.clipping.planes.push_back(clip_tools::facingCamera(bounds, camera));
            s.clipping.planes.front() = change(s.clipping.planes.front());
            s.clipping.planes.front().enabled = true;
        },
        dragging ? QStringLiteral("clip-plane-drag") : QString(), dragging);
}

void RenderView::alignClipPlane(int axis) {
    editClipPlane(tr("Align the clip plane"), [&](const ClipPlane& p) { return clip_tools::alignWithAxis(p, axis); }, false);
}

void RenderView::resetClipPlane() {
    const Box3 bounds = sceneBounds();
    const Camera camera = currentCamera();
    editClipPlane(tr("Reset the clip plane"), [&](const ClipPlane& p) {
        ClipPlane reset = clip_tools::facingCamera(bounds, camera);
        reset.clipsModel = p.clipsModel;
        reset.layers = p.layers;
        return reset;
    }, false);
}

void RenderView::mouseReleaseEvent(QMouseEvent* event) {
    const QPoint pos = event->position().toPoint();
    if (pick_ && event->button() == Qt::LeftButton && (pos - pressPosition_).manhattanLength() <= 4) {
        // A click, not a drag: hand over what lies under it.
        drag_ = Drag::None;
        const auto picked = std::move(pick_);
        cancelPick();
        if (const auto result = probeAt(pos)) picked(*result);
        event->accept();
        return;
    }
    if (drag_ == Drag::Light || drag_ == Drag::TurnClip || drag_ == Drag::SlideClip) document_.sealMerging();
    const bool click = drag_ == Drag::Orbit && event->button() == Qt::LeftButton && (pos - pressPosition_).manhattanLength() <= 4;
    drag_ = Drag::None;
    stillTimer_.start();
    if (click) {
        // A click selects the part under it (the window shows what it is); the orbit did nothing.
        const auto part = partAt(pos);
        emit modelPartClicked(part ? static_cast<int>(*part) : -1);
    }
    event->accept();
}

void RenderView::mouseDoubleClickEvent(QMouseEvent* event) {
    // The first click of the pair already selected the part; the second frames it.
    if (event->button() == Qt::LeftButton && !pick_) {
        const auto mesh = document_.mesh();
        if (const auto part = partAt(event->position().toPoint()); part && mesh) frameBox(mesh->partBounds(*part));
    }
    event->accept();
}

std::optional<std::size_t> RenderView::partAt(QPoint pos) {
    // The GL frame answers without the CPU probe (which builds the mesh's ray-tracing hierarchy).
    std::optional<std::size_t> part;
    if (const auto gpu = gpuPickAt(pos)) {
        part = gpu->part;
    } else if (const auto result = probeAt(pos)) {
        part = result->part;
    }
    const auto mesh = document_.mesh();
    if (!part || !mesh || *part >= mesh->parts.size()) return std::nullopt;
    return part;
}

std::optional<RenderView::GpuPick> RenderView::gpuPickAt(QPoint pos) {
    if (!renderer_ || !pickRays_ || !compositeComplete_ || width() <= 0 || height() <= 0) return std::nullopt;
    if (pos.x() < 0 || pos.y() < 0 || pos.x() >= width() || pos.y() >= height()) return std::nullopt;
    // Logical pixel -> the device pixel under its centre.
    const int w = pickFrameSize_.width(), h = pickFrameSize_.height();
    const int x = std::clamp(static_cast<int>((pos.x() + 0.5) * w / width()), 0, w - 1);
    const int y = std::clamp(static_cast<int>((pos.y() + 0.5) * h / height()), 0, h - 1);
    render::PixelParts parts;
    try {
        makeCurrent();
        struct Done {
            RenderView* view;
            ~Done() { view->doneCurrent(); }
        } done{this};
        parts = renderer_->partsAt(x, y);
    } catch (const Error&) {
        return std::nullopt;
    }
    GpuPick pick;
    if (const auto selected = parts.selected()) {
        const glm::vec3 d = pickRays_->direction(static_cast<float>(x) + 0.5f, static_cast<float>(h - 1 - y) + 0.5f);
        pick.part = selected->part;
        pick.point = glm::dvec3(pickRays_->eye) + static_cast<double>(selected->distance) * glm::dvec3(d);
        pick.translucent = selected->translucent;
    }
    return pick;
}

void RenderView::wheelEvent(QWheelEvent* event) {
    const double steps = event->angleDelta().y() / 120.0;
    if (steps == 0.0) return;
    interacted();
    document_.setCamera(navigation::fitClipPlanes(navigation::zoom(currentCamera(), std::pow(0.85, steps)), sceneBounds()));
    event->accept();
}

void RenderView::keyPressEvent(QKeyEvent* event) {
    if (event->key() == Qt::Key_Control) {
        ctrlHeld_ = true;
        update();
    }
    if (event->key() == Qt::Key_Shift) {
        shiftHeld_ = true;
        update();
    }
    if (event->key() == Qt::Key_Escape && pick_) {
        cancelPick();
        return;
    }
    if ((event->modifiers() & (Qt::ControlModifier | Qt::AltModifier | Qt::ShiftModifier)) == Qt::ShiftModifier) {
        switch (event->key()) {
            case Qt::Key_X: alignClipPlane(0); return;
            case Qt::Key_Y: alignClipPlane(1); return;
            case Qt::Key_Z: alignClipPlane(2); return;
            case Qt::Key_R: resetClipPlane(); return;
            default: break;
        }
    }
    const bool plain = (event->modifiers() & (Qt::ControlModifier | Qt::AltModifier | Qt::ShiftModifier)) == 0;
    if (plain) {
        switch (event->key()) {
            case Qt::Key_X: viewAlongAxis(0); return;
            case Qt::Key_Y: viewAlongAxis(1); return;
            case Qt::Key_Z: viewAlongAxis(2); return;
            case Qt::Key_Home: resetView(); return;
            default: break;
        }
    }
    QOpenGLWidget::keyPressEvent(event);
}

void RenderView::keyReleaseEvent(QKeyEvent* event) {
    if (event->key() == Qt::Key_Control) {
        ctrlHeld_ = false;
        update();
    }
    if (event->key() == Qt::Key_Shift) {
        shiftHeld_ = false;
        update();
    }
    QOpenGLWidget::keyReleaseEvent(event);
}

void RenderView::leaveEvent(QEvent* event) {
    probeTimer_.stop();
    probePos_ = QPoint(-1, -1);
    emit probeTextChanged(QString());
    QOpenGLWidget::leaveEvent(event);
}

std::optional<ValueProbe::Result> RenderView::probeAt(QPoint pos) {
    if (pos.x() < 0 || pos.y() < 0 || pos.x() >= width() || pos.y() >= height()) return std::nullopt;
    try {
        if (probeStale_ || !probe_.ready()) {
            std::vector<std::size_t> indices;
            SceneData sceneData = document_.renderData(&indices);
            sceneData.scene.camera = currentCamera();
            probe_.update(sceneData, indices, std::max(1, width()), std::max(1, height()));
            probeStale_ = false;
        }
    } catch (const Error&) {
        return std::nullopt;
    }
    ValueProbe::Result result = probe_.probe(static_cast<float>(pos.x()) + 0.5f, static_cast<float>(height() - pos.y()) - 0.5f);
    if (const auto gpu = gpuPickAt(pos)) {
        result.part = gpu->part;
        result.partPoint = gpu->point;
        result.partTranslucent = gpu->translucent;
    }
    return result;
}

void RenderView::updateProbe() {
    const auto result = probeAt(probePos_);
    if (!result) {
        emit probeTextChanged(QString());
        return;
    }
    QStringList parts;
    if (result->surfacePoint) {
        const glm::dvec3 p = *result->surfacePoint;
        parts << tr("x %1  y %2  z %3 m").arg(p.x, 0, 'f', 2).arg(p.y, 0, 'f', 2).arg(p.z, 0, 'f', 2);
    }
    if (const auto mesh = document_.mesh(); mesh && result->part && *result->part < mesh->parts.size()) {
        const MeshPart& part = mesh->parts[*result->part];
        QString name = QString::fromStdString(part.name.empty() ? part.id : part.name);
        if (!part.type.empty()) name += QStringLiteral(" (%1)").arg(QString::fromStdString(part.type));
        // The values and the point are those behind the pane: say so beside its name.
        if (result->partTranslucent) name += tr(" [translucent: values behind it]");
        parts << name;
    }
    for (const ValueProbe::LayerValue& v : result->layers) parts << QString::fromStdString(ValueProbe::describe(v));
    emit probeTextChanged(parts.join(QStringLiteral("   |   ")));
}

Image RenderView::renderImage(int width, int height) {
    makeCurrent();
    struct Done {
        RenderView* view;
        ~Done() { view->doneCurrent(); }
    } done{this};
    if (!renderer_) throw Error("no OpenGL 4.5 renderer: " + renderError_.toStdString());
    SceneData sceneData = document_.renderData();
    sceneData.scene.camera = currentCamera();
    const render::FrameSetup frame = render::prepareFrame(sceneData, width, height);
    // The renderer's targets now hold this image: the next paint draws the view's frame into them
    // again (the picture would not change, but clicks read those targets).
    invalidateFrame();
    renderer_->render(frame);
    Image image = renderer_->readImage();
    context()->extraFunctions()->glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    context()->extraFunctions()->glPixelStorei(GL_PACK_ALIGNMENT, 4);
    context()->extraFunctions()->glBindFramebuffer(GL_FRAMEBUFFER, defaultFramebufferObject());
    update();
    return image;
}

}  // namespace bauvox::app
