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
    /// 0, 1, ..., parts - 1: the per-instance part index (shader::kAttribPart) each part's draw
    /// picks with its base instance, so the mesh pass knows the part of every fragment without a
    /// per-vertex copy (and without assuming parts share no vertices).
    gl::Buffer partIndices;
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
    std::vector<std::uint32_t> partIndices(std::max<std::size_t>(mesh->parts.size(), 1));
    for (std::size_t i = 0; i < partIndices.size(); ++i) partIndices[i] = static_cast<std::uint32_t>(i);
    upload(b.partIndices, partIndices);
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
    glVertexArrayVertexBuffer(vao, shader::kAttribPart, b.partIndices.id(), 0, static_cast<GLsizei>(sizeof(std::uint32_t)));
    glVertexArrayAttribIFormat(vao, shader::kAttribPart, 1, GL_UNSIGNED_INT, 0);
    glVertexArrayAttribBinding(vao, shader::kAttribPart, shader::kAttribPart);
    glVertexArrayBindingDivisor(vao, shader::kAttribPart, 1);
    glEnableVertexArrayAttrib(vao, shader::kAttribPart);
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

/// One glMultiDrawElementsIndirect command (the layout GL reads).
struct DrawCommand {
    GLuint count = 0;
    GLuint instanceCount = 1;
    GLuint firstIndex = 0;
    GLint baseVertex = 0;
    /// The part's index: the instance attribute shader::kAttribPart reads element baseInstance.
    GLuint baseInstance = 0;
};

/// The index ranges of the parts one multi-draw call draws, each with its part's index.
struct PartRanges {
    std::vector<DrawCommand> commands;
    /// Where the commands start in the frame's indirect buffer (set when it is filled).
    std::size_t first = 0;
    void add(const MeshPart& range, std::size_t part) {
        commands.push_back({range.indexCount, 1, range.firstIndex, 0, static_cast<GLuint>(part)});
    }
    /// Draws them; the frame's indirect buffer is bound to GL_DRAW_INDIRECT_BUFFER.
    void draw() const {
        if (commands.empty()) return;
        glMultiDrawElementsIndirect(GL_TRIANGLES, GL_UNSIGNED_INT, reinterpret_cast<const void*>(first * sizeof(DrawCommand)),
                                    static_cast<GLsizei>(commands.size()), 0);
    }
};

/// Whether the current context offers extension @p name.
bool hasExtension(const char* name) {
    GLint count = 0;
    glGetIntegerv(GL_NUM_EXTENSIONS, &count);
    for (GLint i = 0; i < count; ++i) {
        const auto* e = reinterpret_cast<const char*>(glGetStringi(GL_EXTENSIONS, static_cast<GLuint>(i)));
        if (e && std::strcmp(e, name) == 0) return true;
    }
    return false;
}

/// Half the dedicated video memory the driver reports (GL_NVX_gpu_memory_info), else half the free
/// texture memory (GL_ATI_meminfo); 0 (no budget) when it reports neither, as llvmpipe does. Half:
/// the rest is for dense layers, framebuffers, meshes and other programs.
std::uint64_t reportedBudget() {
    constexpr GLenum kDedicatedVideoMemoryNvx = 0x9047;  // GL_GPU_MEMORY_INFO_DEDICATED_VIDMEM_NVX, KiB
    constexpr GLenum kTextureFreeMemoryAti = 0x87FC;     // GL_TEXTURE_FREE_MEMORY_ATI, KiB (4 values)
    GLint kib[4] = {0, 0, 0, 0};
    if (hasExtension("GL_NVX_gpu_memory_info")) {
        glGetIntegerv(kDedicatedVideoMemoryNvx, kib);
    } else if (hasExtension("GL_ATI_meminfo")) {
        glGetIntegerv(kTextureFreeMemoryAti, kib);
    }
    while (glGetError() != GL_NO_ERROR) {
    }
    return kib[0] > 0 ? static_cast<std::uint64_t>(kib[0]) * 1024 / 2 : 0;
}

}  // namespace

struct GlRenderer::Impl {
    MeshPassProgram meshProgram;
    RaycastPass raycast;
    VolumeTextureCache textures;
    bool emptySpaceSkipping = true;
    bool coarseSkipping = false;
    /// Per layer of the last frame synced: drawn from bricks.
    std::vector<bool> bricked;
    BrickStreaming streaming;
    std::uint64_t driverBudget = 0;

    // Off-screen targets, recreated when the frame size changes.
    int width = 0, height = 0;
    gl::Texture meshColour, meshDistance, meshDepth, result, resultDistance, resultDepth;
    // Part ids (R32UI, index + 1, 0 for none) of the opaque pass and of peeled layer 0: picking.
    gl::Texture meshPart, translucentPart;
    /// Whether the mesh passes write the part ids (setPartIdsEnabled), and whether the last frame did.
    bool partIds = true, partIdsDrawn = false;
    // Depth peeling: each translucent layer is drawn into the peel target, then copied into its
    // layer of the arrays the ray caster reads (a pass cannot sample the image it draws into).
    gl::Texture peelColour, peelDistance, peelDepth, translucentColours, translucentDistances;
    gl::Framebuffer meshTarget, resultTarget, peelTarget;
    int translucentLayers = 0;

    MeshBuffers mesh;
    /// The frame's draw commands (GL_DRAW_INDIRECT_BUFFER) and how many it has room for.
    gl::Buffer drawCommands;
    std::size_t drawCommandCapacity = 0;

    bool timing = false;
    std::array<gl::Query, 2> queries;
    gl::Query peelQuery;  // did a peeling pass find any surface?
    PassTimings timings;

    Impl() {
        for (gl::Query& q : queries) q = gl::createQuery(GL_TIME_ELAPSED);
        peelQuery = gl::createQuery(GL_ANY_SAMPLES_PASSED);
        driverBudget = reportedBudget();
        textures.setGpuMemoryBudget(driverBudget);
        gl::checkGlError("creating the renderer");
    }

    void resize(int w, int h) {
        if (w == width && h == height) return;
        width = w;
        height = h;
        meshColour = makeTarget(GL_RGBA8, w, h);
        meshDistance = makeTarget(GL_R32F, w, h);
        meshDepth = makeTarget(GL_DEPTH_COMPONENT32F, w, h);
        meshPart = makeTarget(GL_R32UI, w, h);
        translucentPart = makeTarget(GL_R32UI, w, h);
        result = makeTarget(GL_RGBA8, w, h);
        resultDistance = makeTarget(GL_R32F, w, h);
        resultDepth = makeTarget(GL_DEPTH_COMPONENT32F, w, h);
        meshTarget = gl::createFramebuffer();
        glNamedFramebufferTexture(meshTarget.id(), GL_COLOR_ATTACHMENT0 + shader::kOutColour, meshColour.id(), 0);
        glNamedFramebufferTexture(meshTarget.id(), GL_COLOR_ATTACHMENT0 + shader::kOutDistance, meshDistance.id(), 0);
        glNamedFramebufferTexture(meshTarget.id(), GL_COLOR_ATTACHMENT0 + shader::kOutPart, meshPart.id(), 0);
        glNamedFramebufferTexture(meshTarget.id(), GL_DEPTH_ATTACHMENT, meshDepth.id(), 0);
        const GLenum buffers[3] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2};
        glNamedFramebufferDrawBuffers(meshTarget.id(), 3, buffers);
        peelColour = makeTarget(GL_RGBA8, w, h);
        peelDistance = makeTarget(GL_R32F, w, h);
        peelDepth = makeTarget(GL_DEPTH_COMPONENT32F, w, h);
        translucentColours = makeLayeredTarget(GL_RGBA8, w, h, kMaxTranslucentLayers);
        translucentDistances = makeLayeredTarget(GL_R32F, w, h, kMaxTranslucentLayers);
        peelTarget = gl::createFramebuffer();
        glNamedFramebufferTexture(peelTarget.id(), GL_COLOR_ATTACHMENT0 + shader::kOutColour, peelColour.id(), 0);
        glNamedFramebufferTexture(peelTarget.id(), GL_COLOR_ATTACHMENT0 + shader::kOutDistance, peelDistance.id(), 0);
        // Layer 0's part ids go straight to their target: the later layers do not write them.
        glNamedFramebufferTexture(peelTarget.id(), GL_COLOR_ATTACHMENT0 + shader::kOutPart, translucentPart.id(), 0);
        glNamedFramebufferTexture(peelTarget.id(), GL_DEPTH_ATTACHMENT, peelDepth.id(), 0);
        glNamedFramebufferDrawBuffers(peelTarget.id(), 3, buffers);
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
        textures.bindFeedback();
        bricked.assign(frame.layers.size(), false);
        for (std::size_t i = 0; i < frame.layers.size(); ++i) bricked[i] = textures.at(frame.layers[i]).bricked;
    }

    /// Uploads the commands of @p lists into the frame's indirect buffer, one after another.
    void fillDrawCommands(const std::array<PartRanges*, 3>& lists) {
        std::vector<DrawCommand> all;
        for (PartRanges* list : lists) {
            list->first = all.size();
            all.insert(all.end(), list->commands.begin(), list->commands.end());
        }
        if (all.empty()) return;
        if (all.size() > drawCommandCapacity) {
            drawCommandCapacity = std::max(all.size(), 2 * drawCommandCapacity);
            drawCommands = gl::createBuffer();
            glNamedBufferStorage(drawCommands.id(), static_cast<GLsizeiptr>(drawCommandCapacity * sizeof(DrawCommand)), nullptr,
                                 GL_DYNAMIC_STORAGE_BIT);
        }
        glNamedBufferSubData(drawCommands.id(), 0, static_cast<GLsizeiptr>(all.size() * sizeof(DrawCommand)), all.data());
    }

    /// Rows [firstRow, firstRow + rowCount) are the band being drawn (GL rows, bottom first).
    void drawMesh(const FrameSetup& frame, int firstRow, int rowCount) {
        const float background[4] = {frame.background.r, frame.background.g, frame.background.b, 1.0f};
        const float noHit[4] = {kNoHit, 0, 0, 0};
        const GLuint noPart[4] = {0, 0, 0, 0};
        const float farDepth = 1.0f;
        glClearNamedFramebufferfv(meshTarget.id(), GL_COLOR, shader::kOutColour, background);
        glClearNamedFramebufferfv(meshTarget.id(), GL_COLOR, shader::kOutDistance, noHit);
        // Without part ids the third draw buffer is GL_NONE: the fragment shader's id output is
        // dropped before any write (on llvmpipe the writes cost up to 80 % of a glazed model's mesh
        // pass), and the targets are neither cleared nor read.
        const GLenum drawBuffers[3] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2};
        const GLsizei firstPassBuffers = partIds ? 3 : 2;
        glNamedFramebufferDrawBuffers(meshTarget.id(), firstPassBuffers, drawBuffers);
        glNamedFramebufferDrawBuffers(peelTarget.id(), firstPassBuffers, drawBuffers);
        partIdsDrawn = partIds;
        if (partIds) {
            glClearNamedFramebufferuiv(meshTarget.id(), GL_COLOR, shader::kOutPart, noPart);
            glClearNamedFramebufferuiv(peelTarget.id(), GL_COLOR, shader::kOutPart, noPart);
        }
        glClearNamedFramebufferfv(meshTarget.id(), GL_DEPTH, 0, &farDepth);
        translucentLayers = 0;
        if (!frame.mesh) return;
        // Visible parts drawn as their material says, and x-rayed ones (translucent at most kXrayOpacity).
        PartRanges plain, xrayed, glazed;  // glazed: the plain parts with translucent triangles
        for (std::size_t i = 0; i < frame.mesh->parts.size(); ++i) {
            const MeshPart& part = frame.mesh->parts[i];
            if (i >= frame.partVisible.size() || !frame.partVisible[i] || part.indexCount == 0) continue;
            const bool xray = i < frame.partXray.size() && frame.partXray[i];
            (xray ? xrayed : plain).add(part, i);
            if (!xray && mesh.translucentRanges[i].indexCount > 0) glazed.add(mesh.translucentRanges[i], i);
        }
        fillDrawCommands({&plain, &xrayed, &glazed});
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
        glBindBuffer(GL_DRAW_INDIRECT_BUFFER, drawCommands.id());
        const auto drawParts = [&](int peelLayer) {
            meshProgram.setPeeling(peelLayer, 1.0f);
            if (peelLayer < 0) {
                plain.draw();
            } else if (!glazed.commands.empty()) {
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
        if (!glazed.commands.empty() || !xrayed.commands.empty()) {
            glBindFramebuffer(GL_FRAMEBUFFER, peelTarget.id());
            glBindTextureUnit(shader::kUnitPeelOpaqueDistance, meshDistance.id());
            const float clearColour[4] = {0, 0, 0, 0};
            // Only the band's rows: the rest keep the layers of the bands drawn before.
            const int y0 = std::clamp(firstRow, 0, height);
            const int rows = std::clamp(firstRow + rowCount, 0, height) - y0;
            for (int k = 0; k < kMaxTranslucentLayers; ++k) {
                // Layer 0's part ids stay (the target was cleared above); deeper layers do not write
                // them (no draw buffer: cheaper than a colour mask, which still runs the output).
                if (k == 1) glNamedFramebufferDrawBuffers(peelTarget.id(), 2, drawBuffers);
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
                if (rows > 0) {
                    glCopyImageSubData(peelColour.id(), GL_TEXTURE_2D, 0, 0, y0, 0, translucentColours.id(), GL_TEXTURE_2D_ARRAY, 0, 0, y0,
                                       k, width, rows, 1);
                    glCopyImageSubData(peelDistance.id(), GL_TEXTURE_2D, 0, 0, y0, 0, translucentDistances.id(), GL_TEXTURE_2D_ARRAY, 0, 0,
                                       y0, k, width, rows, 1);
                }
                translucentLayers = k + 1;
            }
        }
        glBindBuffer(GL_DRAW_INDIRECT_BUFFER, 0);
        glDisable(GL_DEPTH_TEST);
    }

    void drawVolumes(const FrameSetup& frame) {
        glBindFramebuffer(GL_FRAMEBUFFER, resultTarget.id());
        glViewport(0, 0, width, height);
        raycast.draw(frame, textures,
                     {meshColour.id(), meshDistance.id(), translucentColours.id(), translucentDistances.id(), translucentLayers},
                     emptySpaceSkipping, coarseSkipping);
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
    r.drawMesh(frame, firstRow, rowCount);
    if (r.timing) {
        glEndQuery(GL_TIME_ELAPSED);
        glBeginQuery(GL_TIME_ELAPSED, r.queries[1].id());
    }
    r.drawVolumes(frame);
    r.streaming = r.textures.collectFeedback();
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

namespace {

void requirePartIds(bool drawn) {
    if (!drawn) throw Error("the last frame was drawn without part ids (GlRenderer::setPartIdsEnabled(false))");
}

}  // namespace

PixelParts GlRenderer::partsAt(int x, int y) const {
    const Impl& r = *impl_;
    requirePartIds(r.partIdsDrawn);
    if (x < 0 || y < 0 || x >= r.width || y >= r.height) {
        throw Error("pixel (" + std::to_string(x) + ", " + std::to_string(y) + ") lies outside the last frame of " +
                    std::to_string(r.width) + " x " + std::to_string(r.height));
    }
    const int row = r.height - 1 - y;  // GL's rows run bottom to top
    const auto readUint = [&](const gl::Texture& t) {
        GLuint v = 0;
        glGetTextureSubImage(t.id(), 0, x, row, 0, 1, 1, 1, GL_RED_INTEGER, GL_UNSIGNED_INT, sizeof v, &v);
        return static_cast<std::uint32_t>(v);
    };
    const auto readFloat = [&](const gl::Texture& t, int layer) {
        float v = kNoHit;
        glGetTextureSubImage(t.id(), 0, x, row, layer, 1, 1, 1, GL_RED, GL_FLOAT, sizeof v, &v);
        return v;
    };
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    PixelParts parts;
    parts.opaquePart = readUint(r.meshPart);
    parts.opaqueDistance = readFloat(r.meshDistance, 0);
    // The part target is cleared every frame; the peeled distances only where a layer was peeled.
    parts.translucentPart = readUint(r.translucentPart);
    if (parts.translucentPart > 0) parts.translucentDistance = readFloat(r.translucentDistances, 0);
    parts.surfaceDistance = readFloat(r.resultDistance, 0);
    gl::checkGlError("reading a pixel's parts back");
    return parts;
}

PartIds GlRenderer::readPartIds() const {
    const Impl& r = *impl_;
    requirePartIds(r.partIdsDrawn);
    PartIds ids;
    ids.width = r.width;
    ids.height = r.height;
    const auto w = static_cast<std::size_t>(r.width);
    const auto read = [&](const gl::Texture& t) {
        std::vector<std::uint32_t> rows(w * static_cast<std::size_t>(r.height));
        glPixelStorei(GL_PACK_ALIGNMENT, 4);
        glGetTextureImage(t.id(), 0, GL_RED_INTEGER, GL_UNSIGNED_INT, static_cast<GLsizei>(rows.size() * sizeof(std::uint32_t)),
                          rows.data());
        std::vector<std::uint32_t> out(rows.size());
        for (int y = 0; y < r.height; ++y) {
            std::memcpy(out.data() + static_cast<std::size_t>(r.height - 1 - y) * w, rows.data() + static_cast<std::size_t>(y) * w,
                        w * sizeof(std::uint32_t));
        }
        return out;
    };
    ids.opaque = read(r.meshPart);
    ids.translucent = read(r.translucentPart);
    gl::checkGlError("reading the part ids back");
    return ids;
}

unsigned GlRenderer::resultFramebuffer() const noexcept { return impl_->resultTarget.id(); }

const std::vector<bool>& GlRenderer::lastEmptySpaceSkipping() const noexcept { return impl_->raycast.lastSkipping(); }

void GlRenderer::setEmptySpaceSkipping(bool enabled) noexcept { impl_->emptySpaceSkipping = enabled; }

void GlRenderer::setCoarseSkipping(bool enabled) noexcept { impl_->coarseSkipping = enabled; }

const std::vector<bool>& GlRenderer::lastCoarseSkipping() const noexcept { return impl_->raycast.lastCoarseSkipping(); }

void GlRenderer::setBricking(Bricking bricking) { impl_->textures.setBricking(bricking); }

void GlRenderer::setLevelOfDetail(bool enabled) { impl_->textures.setMipmaps(enabled); }

bool GlRenderer::softwareRasterizer() const {
    const auto* name = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
    const std::string renderer = name ? name : "";
    return renderer.find("llvmpipe") != std::string::npos || renderer.find("softpipe") != std::string::npos ||
           renderer.find("swrast") != std::string::npos;
}

int GlRenderer::max3dTextureSize() const {
    GLint size = 0;
    glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &size);
    return size;
}

void GlRenderer::setGpuMemoryBudget(std::uint64_t bytes) { impl_->textures.setGpuMemoryBudget(bytes); }

std::uint64_t GlRenderer::gpuMemoryBudget() const noexcept { return impl_->textures.gpuMemoryBudget(); }

std::uint64_t GlRenderer::driverGpuMemoryBudget() const { return impl_->driverBudget; }

const BrickStreaming& GlRenderer::lastStreaming() const noexcept { return impl_->streaming; }

int GlRenderer::renderExact(const FrameSetup& frame, int maxFrames) {
    for (int k = 1; k <= maxFrames; ++k) {
        render(frame);
        const BrickStreaming& s = impl_->streaming;
        if (s.exact) return k;
        if (!s.shortfall.empty()) throw Error(s.shortfall + ": no exact frame (a larger --gpu-memory, or a smaller image, may help)");
    }
    throw Error("the frame still drew stand-ins for " + std::to_string(impl_->streaming.wanted) + " bricks after " + std::to_string(maxFrames) +
                " draws under the GPU memory budget (bricks kept being evicted): no exact frame");
}

std::vector<bool> GlRenderer::lastBricked() const { return impl_->bricked; }

std::uint64_t GlRenderer::residentVolumeBytes() const noexcept { return impl_->textures.residentBytes(); }

void GlRenderer::setTimingEnabled(bool enabled) noexcept { impl_->timing = enabled; }

void GlRenderer::setPartIdsEnabled(bool enabled) noexcept { impl_->partIds = enabled; }

PassTimings GlRenderer::lastTimings() const noexcept { return impl_->timings; }

Image renderHeadless(const FrameSetup& frame) {
    EglContext context;
    GlRenderer renderer;
    renderer.setPartIdsEnabled(false);  // nothing picks in a one-off render
    renderer.renderExact(frame);
    return renderer.readImage();
}

}  // namespace bauvox::render
