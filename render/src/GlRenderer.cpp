#include "bauvox/render/GlRenderer.hpp"

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "GlFunctions.hpp"
#include "PassPrograms.hpp"
#include "RaycastPass.hpp"
#include "ShaderInterface.hpp"
#include "VolumeTextureCache.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/render/EglContext.hpp"
#include "gl/Handle.hpp"
#include "gl/ProgramBuilder.hpp"

namespace bauvox::render {

namespace {

/// The GPU copy of a mesh: one vertex array, drawn part by part.
struct MeshBuffers {
    std::shared_ptr<const Mesh> keepAlive;
    gl::VertexArray vao;
    gl::Buffer positions, normals, colours, indices;
    /// The triangles with a translucent vertex, grouped by part as in `indices`, and each part's
    /// range in it (MeshPart::firstIndex/indexCount style): what the peeling passes draw of parts
    /// that are not x-rayed (no range anywhere: no peeling without x-ray).
    gl::Buffer translucentIndices;
    std::vector<MeshPart> translucentRanges;
    bool hasTranslucentTriangles = false;
};

MeshBuffers uploadMesh(const std::shared_ptr<const Mesh>& mesh) {
    MeshBuffers b;
    b.keepAlive = mesh;
    std::vector<std::uint32_t> translucent;
    for (const MeshPart& part : mesh->parts) {
        MeshPart range;
        range.firstIndex = static_cast<std::uint32_t>(translucent.size());
        for (std::uint32_t i = part.firstIndex; i + 2 < part.firstIndex + part.indexCount; i += 3) {
            const std::uint32_t* t = mesh->indices.data() + i;
            if (std::any_of(t, t + 3, [&](std::uint32_t v) { return Mesh::isTranslucent(mesh->colours[v].a); })) {
                translucent.insert(translucent.end(), t, t + 3);
            }
        }
        range.indexCount = static_cast<std::uint32_t>(translucent.size()) - range.firstIndex;
        b.translucentRanges.push_back(std::move(range));
    }
    b.hasTranslucentTriangles = !translucent.empty();
    b.vao = gl::createVertexArray();
    const auto upload = [](gl::Buffer& buffer, const auto& data) {
        buffer = gl::createBuffer();
        glNamedBufferStorage(buffer.id(), static_cast<GLsizeiptr>(data.size() * sizeof(data[0])), data.data(), 0);
    };
    upload(b.positions, mesh->positions);
    upload(b.normals, mesh->normals);
    upload(b.colours, mesh->colours);
    upload(b.indices, mesh->indices);
    if (b.hasTranslucentTriangles) upload(b.translucentIndices, translucent);
    const GLuint vao = b.vao.id();
    struct Attribute {
        GLuint location;
        GLuint buffer;
        GLint components;
    };
    const std::array<Attribute, 3> attributes{{{shader::kAttribPosition, b.positions.id(), 3},
                                               {shader::kAttribNormal, b.normals.id(), 3},
                                               {shader::kAttribColour, b.colours.id(), 4}}};
    for (const Attribute& a : attributes) {
        glVertexArrayVertexBuffer(vao, a.location, a.buffer, 0, static_cast<GLsizei>(a.components * sizeof(float)));
        glVertexArrayAttribFormat(vao, a.location, a.components, GL_FLOAT, GL_FALSE, 0);
        glVertexArrayAttribBinding(vao, a.location, a.location);
        glEnableVertexArrayAttrib(vao, a.location);
    }
    glVertexArrayElementBuffer(vao, b.indices.id());
    gl::checkGlError("uploading the mesh");
    return b;
}

gl::Texture makeTarget(GLenum format, int width, int height) {
    gl::Texture t = gl::createTexture(GL_TEXTURE_2D);
    glTextureStorage2D(t.id(), 1, format, width, height);
    glTextureParameteri(t.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(t.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    return t;
}

gl::Texture makeLayeredTarget(GLenum format, int width, int height, int layers) {
    gl::Texture t = gl::createTexture(GL_TEXTURE_2D_ARRAY);
    glTextureStorage3D(t.id(), 1, format, width, height, layers);
    glTextureParameteri(t.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(t.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    return t;
}

/// The index ranges of the parts one multi-draw call draws.
struct PartRanges {
    std::vector<GLsizei> counts;
    std::vector<const void*> offsets;
    void add(const MeshPart& part) {
        counts.push_back(static_cast<GLsizei>(part.indexCount));
        offsets.push_back(reinterpret_cast<const void*>(static_cast<std::uintptr_t>(part.firstIndex) * sizeof(std::uint32_t)));
    }
    void draw() const {
        if (counts.empty()) return;
        glMultiDrawElements(GL_TRIANGLES, counts.data(), GL_UNSIGNED_INT, offsets.data(), static_cast<GLsizei>(counts.size()));
    }
};

}  // namespace

struct GlRenderer::Impl {
    MeshPassProgram meshProgram;
    RaycastPass raycast;
    VolumeTextureCache textures;
    bool emptySpaceSkipping = true;
    /// Per layer of the last frame synced: drawn from bricks.
    std::vector<bool> bricked;

    // Off-screen targets, recreated when the frame size changes.
    int width = 0, height = 0;
    gl::Texture meshColour, meshDistance, meshDepth, result, resultDistance, resultDepth;
    // Depth peeling: each translucent layer is drawn into the peel target, then copied into its
    // layer of the arrays the ray caster reads (a pass cannot sample the image it draws into).
    gl::Texture peelColour, peelDistance, peelDepth, translucentColours, translucentDistances;
    gl::Framebuffer meshTarget, resultTarget, peelTarget;
    int translucentLayers = 0;

    MeshBuffers mesh;

    bool timing = false;
    std::array<gl::Query, 2> queries;
    gl::Query peelQuery;  // did a peeling pass find any surface?
    PassTimings timings;

    Impl() {
        for (gl::Query& q : queries) q = gl::createQuery(GL_TIME_ELAPSED);
        peelQuery = gl::createQuery(GL_ANY_SAMPLES_PASSED);
        gl::checkGlError("creating the renderer");
    }

    void resize(int w, int h) {
        if (w == width && h == height) return;
        width = w;
        height = h;
        meshColour = makeTarget(GL_RGBA8, w, h);
        meshDistance = makeTarget(GL_R32F, w, h);
        meshDepth = makeTarget(GL_DEPTH_COMPONENT32F, w, h);
        result = makeTarget(GL_RGBA8, w, h);
        resultDistance = makeTarget(GL_R32F, w, h);
        resultDepth = makeTarget(GL_DEPTH_COMPONENT32F, w, h);
        meshTarget = gl::createFramebuffer();
        glNamedFramebufferTexture(meshTarget.id(), GL_COLOR_ATTACHMENT0 + shader::kOutColour, meshColour.id(), 0);
        glNamedFramebufferTexture(meshTarget.id(), GL_COLOR_ATTACHMENT0 + shader::kOutDistance, meshDistance.id(), 0);
        glNamedFramebufferTexture(meshTarget.id(), GL_DEPTH_ATTACHMENT, meshDepth.id(), 0);
        const GLenum buffers[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
        glNamedFramebufferDrawBuffers(meshTarget.id(), 2, buffers);
        peelColour = makeTarget(GL_RGBA8, w, h);
        peelDistance = makeTarget(GL_R32F, w, h);
        peelDepth = makeTarget(GL_DEPTH_COMPONENT32F, w, h);
        translucentColours = makeLayeredTarget(GL_RGBA8, w, h, kMaxTranslucentLayers);
        translucentDistances = makeLayeredTarget(GL_R32F, w, h, kMaxTranslucentLayers);
        peelTarget = gl::createFramebuffer();
        glNamedFramebufferTexture(peelTarget.id(), GL_COLOR_ATTACHMENT0 + shader::kOutColour, peelColour.id(), 0);
        glNamedFramebufferTexture(peelTarget.id(), GL_COLOR_ATTACHMENT0 + shader::kOutDistance, peelDistance.id(), 0);
        glNamedFramebufferTexture(peelTarget.id(), GL_DEPTH_ATTACHMENT, peelDepth.id(), 0);
        glNamedFramebufferDrawBuffers(peelTarget.id(), 2, buffers);
        resultTarget = gl::createFramebuffer();
        glNamedFramebufferTexture(resultTarget.id(), GL_COLOR_ATTACHMENT0 + shader::kOutColour, result.id(), 0);
        glNamedFramebufferTexture(resultTarget.id(), GL_COLOR_ATTACHMENT0 + shader::kOutDistance, resultDistance.id(), 0);
        glNamedFramebufferTexture(resultTarget.id(), GL_DEPTH_ATTACHMENT, resultDepth.id(), 0);
        glNamedFramebufferDrawBuffers(resultTarget.id(), 2, buffers);
        for (GLuint fbo : {meshTarget.id(), resultTarget.id(), peelTarget.id()}) {
            if (glCheckNamedFramebufferStatus(fbo, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
                throw Error("off-screen framebuffer " + std::to_string(w) + " x " + std::to_string(h) + " is incomplete");
            }
        }
    }

    void syncResources(const FrameSetup& frame) {
        if (frame.mesh && mesh.keepAlive != frame.mesh) mesh = uploadMesh(frame.mesh);
        if (!frame.mesh) mesh = {};
        textures.sync(frame);
        bricked.assign(frame.layers.size(), false);
        for (std::size_t i = 0; i < frame.layers.size(); ++i) bricked[i] = textures.at(frame.layers[i]).bricked;
    }

    void drawMesh(const FrameSetup& frame) {
        const float background[4] = {frame.background.r, frame.background.g, frame.background.b, 1.0f};
        const float noHit[4] = {kNoHit, 0, 0, 0};
        const float farDepth = 1.0f;
        glClearNamedFramebufferfv(meshTarget.id(), GL_COLOR, shader::kOutColour, background);
        glClearNamedFramebufferfv(meshTarget.id(), GL_COLOR, shader::kOutDistance, noHit);
        glClearNamedFramebufferfv(meshTarget.id(), GL_DEPTH, 0, &farDepth);
        translucentLayers = 0;
        if (!frame.mesh) return;
        // Visible parts drawn as their material says, and x-rayed ones (translucent at most kXrayOpacity).
        PartRanges plain, xrayed, glazed;  // glazed: the plain parts with translucent triangles
        for (std::size_t i = 0; i < frame.mesh->parts.size(); ++i) {
            const MeshPart& part = frame.mesh->parts[i];
            if (i >= frame.partVisible.size() || !frame.partVisible[i] || part.indexCount == 0) continue;
            const bool xray = i < frame.partXray.size() && frame.partXray[i];
            (xray ? xrayed : plain).add(part);
            if (!xray && mesh.translucentRanges[i].indexCount > 0) glazed.add(mesh.translucentRanges[i]);
        }
        glViewport(0, 0, width, height);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        glDisable(GL_CULL_FACE);
        glDisable(GL_BLEND);
        glUseProgram(meshProgram.id());
        meshProgram.setView(frame.viewProjection, frame.rays.eye);
        meshProgram.setLighting(frame.lighting);
        meshProgram.setMaterial(frame.meshMaterial);
        glBindVertexArray(mesh.vao.id());
        const auto drawParts = [&](int peelLayer) {
            meshProgram.setPeeling(peelLayer, 1.0f);
            if (peelLayer < 0) {
                plain.draw();
            } else if (!glazed.counts.empty()) {
                glVertexArrayElementBuffer(mesh.vao.id(), mesh.translucentIndices.id());
                glazed.draw();
                glVertexArrayElementBuffer(mesh.vao.id(), mesh.indices.id());
            }
            meshProgram.setPeeling(peelLayer, Mesh::kXrayOpacity);
            xrayed.draw();
        };
        // The program's samplers need textures of their types on their units even where the
        // opaque pass does not read them (the ray caster leaves 2D textures there), and none that
        // the pass draws into.
        glBindTextureUnit(shader::kUnitPeelOpaqueDistance, peelDistance.id());
        glBindTextureUnit(shader::kUnitPeelDistances, translucentDistances.id());
        glBindFramebuffer(GL_FRAMEBUFFER, meshTarget.id());
        drawParts(-1);
        if (!glazed.counts.empty() || !xrayed.counts.empty()) {
            glBindFramebuffer(GL_FRAMEBUFFER, peelTarget.id());
            glBindTextureUnit(shader::kUnitPeelOpaqueDistance, meshDistance.id());
            const float clearColour[4] = {0, 0, 0, 0};
            for (int k = 0; k < kMaxTranslucentLayers; ++k) {
                glClearNamedFramebufferfv(peelTarget.id(), GL_COLOR, shader::kOutColour, clearColour);
                glClearNamedFramebufferfv(peelTarget.id(), GL_COLOR, shader::kOutDistance, noHit);
                glClearNamedFramebufferfv(peelTarget.id(), GL_DEPTH, 0, &farDepth);
                glBeginQuery(GL_ANY_SAMPLES_PASSED, peelQuery.id());
                drawParts(k);
                glEndQuery(GL_ANY_SAMPLES_PASSED);
                // No pixel has a surface behind layer k - 1: the layers so far are all there are.
                GLuint found = 0;
                glGetQueryObjectuiv(peelQuery.id(), GL_QUERY_RESULT, &found);
                if (!found) break;
                glCopyImageSubData(peelColour.id(), GL_TEXTURE_2D, 0, 0, 0, 0, translucentColours.id(), GL_TEXTURE_2D_ARRAY, 0, 0, 0, k,
                                   width, height, 1);
                glCopyImageSubData(peelDistance.id(), GL_TEXTURE_2D, 0, 0, 0, 0, translucentDistances.id(), GL_TEXTURE_2D_ARRAY, 0, 0, 0,
                                   k, width, height, 1);
                translucentLayers = k + 1;
            }
        }
        glDisable(GL_DEPTH_TEST);
    }

    void drawVolumes(const FrameSetup& frame) {
        glBindFramebuffer(GL_FRAMEBUFFER, resultTarget.id());
        glViewport(0, 0, width, height);
        raycast.draw(frame, textures,
                     {meshColour.id(), meshDistance.id(), translucentColours.id(), translucentDistances.id(), translucentLayers},
                     emptySpaceSkipping);
    }
};

GlRenderer::GlRenderer() : impl_(std::make_unique<Impl>()) {}

GlRenderer::~GlRenderer() = default;

void GlRenderer::render(const FrameSetup& frame) { renderRows(frame, 0, frame.height); }

void GlRenderer::renderRows(const FrameSetup& frame, int firstRow, int rowCount) {
    Impl& r = *impl_;
    r.resize(frame.width, frame.height);
    // Clears and both passes honour the scissor box, so only the band's pixels are touched (and
    // paid for: the ray caster runs per fragment).
    const bool band = firstRow > 0 || firstRow + rowCount < frame.height;
    struct ScissorOff {
        bool on;
        ~ScissorOff() {
            if (on) glDisable(GL_SCISSOR_TEST);
        }
    } scissorOff{band};
    if (band) {
        glEnable(GL_SCISSOR_TEST);
        glScissor(0, std::max(0, firstRow), frame.width, std::max(0, rowCount));
    }
    r.syncResources(frame);
    r.raycast.uploadClipping(frame);
    if (r.timing) glBeginQuery(GL_TIME_ELAPSED, r.queries[0].id());
    r.drawMesh(frame);
    if (r.timing) {
        glEndQuery(GL_TIME_ELAPSED);
        glBeginQuery(GL_TIME_ELAPSED, r.queries[1].id());
    }
    r.drawVolumes(frame);
    if (r.timing) {
        glEndQuery(GL_TIME_ELAPSED);
        GLuint64 ns[2] = {0, 0};
        glGetQueryObjectui64v(r.queries[0].id(), GL_QUERY_RESULT, &ns[0]);
        glGetQueryObjectui64v(r.queries[1].id(), GL_QUERY_RESULT, &ns[1]);
        r.timings = {static_cast<double>(ns[0]) * 1e-6, static_cast<double>(ns[1]) * 1e-6};
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    gl::checkGlError("rendering a frame");
}

void GlRenderer::prefetch(const FrameSetup& next) { impl_->textures.prefetch(next); }

std::size_t GlRenderer::prefetchHits() const noexcept { return impl_->textures.aheadHits(); }

std::size_t GlRenderer::textureMisses() const noexcept { return impl_->textures.misses(); }

Image GlRenderer::readImage() const {
    const Impl& r = *impl_;
    Image image(r.width, r.height);
    std::vector<std::uint8_t> rows(image.rgba.size());
    glBindFramebuffer(GL_READ_FRAMEBUFFER, r.resultTarget.id());
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, r.width, r.height, GL_RGBA, GL_UNSIGNED_BYTE, rows.data());
    glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
    gl::checkGlError("reading the frame back");
    // GL's rows run bottom to top; images top to bottom.
    const std::size_t stride = static_cast<std::size_t>(r.width) * 4;
    for (int y = 0; y < r.height; ++y) {
        std::memcpy(image.pixel(0, r.height - 1 - y), rows.data() + static_cast<std::size_t>(y) * stride, stride);
    }
    return image;
}

std::vector<float> GlRenderer::readDistances() const {
    const Impl& r = *impl_;
    std::vector<float> rows(static_cast<std::size_t>(r.width) * static_cast<std::size_t>(r.height));
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glGetTextureImage(r.resultDistance.id(), 0, GL_RED, GL_FLOAT, static_cast<GLsizei>(rows.size() * sizeof(float)), rows.data());
    gl::checkGlError("reading the distances back");
    std::vector<float> out(rows.size());
    const auto w = static_cast<std::size_t>(r.width);
    for (int y = 0; y < r.height; ++y) {
        std::memcpy(out.data() + static_cast<std::size_t>(r.height - 1 - y) * w, rows.data() + static_cast<std::size_t>(y) * w, w * sizeof(float));
    }
    return out;
}

unsigned GlRenderer::resultFramebuffer() const noexcept { return impl_->resultTarget.id(); }

const std::vector<bool>& GlRenderer::lastEmptySpaceSkipping() const noexcept { return impl_->raycast.lastSkipping(); }

void GlRenderer::setEmptySpaceSkipping(bool enabled) noexcept { impl_->emptySpaceSkipping = enabled; }

void GlRenderer::setBricking(Bricking bricking) { impl_->textures.setBricking(bricking); }

int GlRenderer::max3dTextureSize() const {
    GLint size = 0;
    glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &size);
    return size;
}

std::vector<bool> GlRenderer::lastBricked() const { return impl_->bricked; }

std::uint64_t GlRenderer::residentVolumeBytes() const noexcept { return impl_->textures.residentBytes(); }

void GlRenderer::setTimingEnabled(bool enabled) noexcept { impl_->timing = enabled; }

PassTimings GlRenderer::lastTimings() const noexcept { return impl_->timings; }

Image renderHeadless(const FrameSetup& frame) {
    EglContext context;
    GlRenderer renderer;
    renderer.render(frame);
    return renderer.readImage();
}

}  // namespace bauvox::render
