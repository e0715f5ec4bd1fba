#include "bauvox/render/GlRenderer.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstring>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <glm/gtc/type_ptr.hpp>

#include "GlFunctions.hpp"
#include "ShaderLibrary.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/render/EglContext.hpp"
#include "gl/Handle.hpp"
#include "gl/ProgramBuilder.hpp"

namespace bauvox::render {

namespace {

/// std140 mirror of `Layer` in shaders/raycast/layers.glsl.
struct GlLayer {
    glm::mat4 buildingToIndex;
    glm::vec4 dims;
    glm::vec4 valueMap;
    glm::ivec4 info;
};
static_assert(sizeof(GlLayer) == 112, "GlLayer must match the std140 layout of Layer");

/// The #defines every shader sees: limits and the RenderMode numbers (MODE_ACCUMULATION, ...).
std::string sharedDefines() {
    std::string d = "#define MAX_LAYERS " + std::to_string(kMaxLayers) + "\n" +
                    "#define TRANSFER_TABLE_SIZE " + std::to_string(kTransferTableSize) + "\n" +
                    "#define MAX_SAMPLES " + std::to_string(kMaxSamplesPerRay) + "\n" +
                    "#define SEE_THROUGH_OPACITY " + std::to_string(Mesh::kSeeThroughOpacity) + "\n";
    for (RenderMode mode : allRenderModes()) {
        std::string name(renderModeName(mode));
        for (char& c : name) c = c == '-' ? '_' : static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
        d += "#define MODE_" + name + " " + std::to_string(static_cast<int>(mode)) + "\n";
    }
    return d;
}

gl::Program buildFromLibrary(const std::string& vertex, const std::string& fragment) {
    const std::string defines = sharedDefines();
    return gl::buildProgram({{GL_VERTEX_SHADER, vertex, ShaderLibrary::load(vertex, defines)},
                             {GL_FRAGMENT_SHADER, fragment, ShaderLibrary::load(fragment, defines)}});
}

/// The GPU copy of one time step of a volume.
struct VolumeTexture {
    std::shared_ptr<const Volume> keepAlive;
    gl::Texture texture;
    /// Multiplies the filtered texel to give the data value (normalised integer formats).
    float valueScale = 1.0f;
};

VolumeTexture uploadVolume(const std::shared_ptr<const Volume>& volume, std::size_t step) {
    GLint maxSize = 0;
    glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &maxSize);
    const Dims3& d = volume->dims();
    for (std::uint64_t n : d) {
        if (n > static_cast<std::uint64_t>(maxSize)) {
            throw Error("volume \"" + volume->name() + "\" (" + std::to_string(d[0]) + " x " + std::to_string(d[1]) +
                        " x " + std::to_string(d[2]) + ") exceeds the GPU's 3D texture size of " + std::to_string(maxSize));
        }
    }
    VolumeTexture out;
    out.keepAlive = volume;
    out.texture = gl::createTexture(GL_TEXTURE_3D);
    const GLuint tex = out.texture.id();
    const auto nx = static_cast<GLsizei>(d[0]), ny = static_cast<GLsizei>(d[1]), nz = static_cast<GLsizei>(d[2]);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    const std::size_t slice = static_cast<std::size_t>(d[0]) * static_cast<std::size_t>(d[1]);
    // 8- and 16-bit integers keep their size on the GPU as normalised formats (linear filtering of
    // those interpolates the integer values exactly as the CPU does); everything else becomes float.
    switch (volume->scalarType()) {
        case ScalarType::UInt8:
            glTextureStorage3D(tex, 1, GL_R8, nx, ny, nz);
            glTextureSubImage3D(tex, 0, 0, 0, 0, nx, ny, nz, GL_RED, GL_UNSIGNED_BYTE, volume->bytes(step).data());
            out.valueScale = 255.0f;
            break;
        case ScalarType::UInt16:
            glTextureStorage3D(tex, 1, GL_R16, nx, ny, nz);
            glTextureSubImage3D(tex, 0, 0, 0, 0, nx, ny, nz, GL_RED, GL_UNSIGNED_SHORT, volume->bytes(step).data());
            out.valueScale = 65535.0f;
            break;
        case ScalarType::Float32:
            glTextureStorage3D(tex, 1, GL_R32F, nx, ny, nz);
            glTextureSubImage3D(tex, 0, 0, 0, 0, nx, ny, nz, GL_RED, GL_FLOAT, volume->bytes(step).data());
            break;
        default: {
            // Convert slice by slice so the temporary stays small.
            glTextureStorage3D(tex, 1, GL_R32F, nx, ny, nz);
            std::vector<float> buffer(slice);
            visitScalarType(volume->scalarType(), [&]<class T>(T) {
                const auto values = volume->values<T>(step);
                for (GLsizei z = 0; z < nz; ++z) {
                    for (std::size_t i = 0; i < slice; ++i) buffer[i] = static_cast<float>(values[static_cast<std::size_t>(z) * slice + i]);
                    glTextureSubImage3D(tex, 0, 0, 0, z, nx, ny, 1, GL_RED, GL_FLOAT, buffer.data());
                }
            });
            break;
        }
    }
    glTextureParameteri(tex, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTextureParameteri(tex, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    for (GLenum wrap : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R}) {
        glTextureParameteri(tex, wrap, GL_CLAMP_TO_EDGE);
    }
    gl::checkGlError("uploading a volume texture");
    return out;
}

/// The GPU copy of a mesh: one vertex array, drawn part by part.
struct MeshBuffers {
    std::shared_ptr<const Mesh> keepAlive;
    gl::VertexArray vao;
    gl::Buffer positions, normals, colours, indices;
};

MeshBuffers uploadMesh(const std::shared_ptr<const Mesh>& mesh) {
    MeshBuffers b;
    b.keepAlive = mesh;
    b.vao = gl::createVertexArray();
    const auto upload = [](gl::Buffer& buffer, const auto& data) {
        buffer = gl::createBuffer();
        glNamedBufferStorage(buffer.id(), static_cast<GLsizeiptr>(data.size() * sizeof(data[0])), data.data(), 0);
    };
    upload(b.positions, mesh->positions);
    upload(b.normals, mesh->normals);
    upload(b.colours, mesh->colours);
    upload(b.indices, mesh->indices);
    const GLuint vao = b.vao.id();
    const std::array<std::pair<GLuint, GLint>, 3> attributes{{{b.positions.id(), 3}, {b.normals.id(), 3}, {b.colours.id(), 4}}};
    for (GLuint i = 0; i < attributes.size(); ++i) {
        const auto [buffer, components] = attributes[i];
        glVertexArrayVertexBuffer(vao, i, buffer, 0, static_cast<GLsizei>(components * sizeof(float)));
        glVertexArrayAttribFormat(vao, i, components, GL_FLOAT, GL_FALSE, 0);
        glVertexArrayAttribBinding(vao, i, i);
        glEnableVertexArrayAttrib(vao, i);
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

}  // namespace

struct GlRenderer::Impl {
    gl::Program meshProgram;
    gl::Program raycastProgram;
    gl::VertexArray emptyVao;
    gl::Buffer layerBlock;
    gl::Texture transferTables;

    // Off-screen targets, recreated when the frame size changes.
    int width = 0, height = 0;
    gl::Texture meshColour, meshDistance, meshDepth, result;
    gl::Framebuffer meshTarget, resultTarget;

    MeshBuffers mesh;
    std::map<std::pair<const Volume*, std::size_t>, VolumeTexture> volumes;

    bool timing = false;
    std::array<gl::Query, 2> queries;
    PassTimings timings;

    void resize(int w, int h) {
        if (w == width && h == height) return;
        width = w;
        height = h;
        meshColour = makeTarget(GL_RGBA8, w, h);
        meshDistance = makeTarget(GL_R32F, w, h);
        meshDepth = makeTarget(GL_DEPTH_COMPONENT32F, w, h);
        result = makeTarget(GL_RGBA8, w, h);
        meshTarget = gl::createFramebuffer();
        glNamedFramebufferTexture(meshTarget.id(), GL_COLOR_ATTACHMENT0, meshColour.id(), 0);
        glNamedFramebufferTexture(meshTarget.id(), GL_COLOR_ATTACHMENT1, meshDistance.id(), 0);
        glNamedFramebufferTexture(meshTarget.id(), GL_DEPTH_ATTACHMENT, meshDepth.id(), 0);
        const GLenum buffers[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
        glNamedFramebufferDrawBuffers(meshTarget.id(), 2, buffers);
        resultTarget = gl::createFramebuffer();
        glNamedFramebufferTexture(resultTarget.id(), GL_COLOR_ATTACHMENT0, result.id(), 0);
        for (GLuint fbo : {meshTarget.id(), resultTarget.id()}) {
            if (glCheckNamedFramebufferStatus(fbo, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
                throw Error("off-screen framebuffer " + std::to_string(w) + " x " + std::to_string(h) + " is incomplete");
            }
        }
    }

    void syncResources(const FrameSetup& frame) {
        if (frame.mesh && mesh.keepAlive != frame.mesh) mesh = uploadMesh(frame.mesh);
        if (!frame.mesh) mesh = {};
        // Keep the textures of the volumes this frame shows; upload the missing ones; drop the rest.
        std::map<std::pair<const Volume*, std::size_t>, VolumeTexture> kept;
        for (const LayerSetup& layer : frame.layers) {
            const auto key = std::make_pair(layer.volume.get(), layer.timeStep);
            if (kept.count(key)) continue;
            if (auto it = volumes.find(key); it != volumes.end()) {
                kept.emplace(key, std::move(it->second));
            } else {
                kept.emplace(key, uploadVolume(layer.volume, layer.timeStep));
            }
        }
        volumes = std::move(kept);
    }

    void drawMesh(const FrameSetup& frame) {
        const float background[4] = {frame.background.r, frame.background.g, frame.background.b, 1.0f};
        const float noHit[4] = {kNoHit, 0, 0, 0};
        const float farDepth = 1.0f;
        glClearNamedFramebufferfv(meshTarget.id(), GL_COLOR, 0, background);
        glClearNamedFramebufferfv(meshTarget.id(), GL_COLOR, 1, noHit);
        glClearNamedFramebufferfv(meshTarget.id(), GL_DEPTH, 0, &farDepth);
        if (!frame.mesh) return;
        glBindFramebuffer(GL_FRAMEBUFFER, meshTarget.id());
        glViewport(0, 0, width, height);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        glDisable(GL_CULL_FACE);
        glDisable(GL_BLEND);
        glUseProgram(meshProgram.id());
        glUniformMatrix4fv(0, 1, GL_FALSE, glm::value_ptr(frame.viewProjection));
        glUniform3fv(1, 1, glm::value_ptr(frame.rays.eye));
        glUniform3fv(2, 1, glm::value_ptr(frame.lighting.towardsLight));
        glUniform3f(3, frame.lighting.ambient, frame.lighting.diffuse, frame.lighting.headlight ? 1.0f : 0.0f);
        std::vector<GLsizei> counts;
        std::vector<const void*> offsets;
        for (std::size_t i = 0; i < frame.mesh->parts.size(); ++i) {
            const MeshPart& part = frame.mesh->parts[i];
            if (i >= frame.partVisible.size() || !frame.partVisible[i] || part.indexCount == 0) continue;
            counts.push_back(static_cast<GLsizei>(part.indexCount));
            offsets.push_back(reinterpret_cast<const void*>(static_cast<std::uintptr_t>(part.firstIndex) * sizeof(std::uint32_t)));
        }
        glBindVertexArray(mesh.vao.id());
        glMultiDrawElements(GL_TRIANGLES, counts.data(), GL_UNSIGNED_INT, offsets.data(), static_cast<GLsizei>(counts.size()));
        glDisable(GL_DEPTH_TEST);
    }

    void drawVolumes(const FrameSetup& frame) {
        std::array<GlLayer, kMaxLayers> block{};
        std::vector<glm::vec4> tables(static_cast<std::size_t>(kTransferTableSize * kMaxLayers), glm::vec4(0.0f));
        for (std::size_t i = 0; i < frame.layers.size(); ++i) {
            const LayerSetup& l = frame.layers[i];
            const VolumeTexture& tex = volumes.at({l.volume.get(), l.timeStep});
            block[i].buildingToIndex = l.buildingToIndex;
            block[i].dims = glm::vec4(l.dims, 0.0f);
            block[i].valueMap = glm::vec4(tex.valueScale, l.rangeMin, 1.0f / (l.rangeMax - l.rangeMin), l.accumulationScale);
            block[i].info = glm::ivec4(static_cast<int>(l.mode), 0, 0, 0);
            std::copy(l.transferTable.begin(), l.transferTable.end(), tables.begin() + static_cast<std::ptrdiff_t>(i * kTransferTableSize));
            glBindTextureUnit(3 + static_cast<GLuint>(i), tex.texture.id());
        }
        glNamedBufferSubData(layerBlock.id(), 0, sizeof(block), block.data());
        glTextureSubImage2D(transferTables.id(), 0, 0, 0, kTransferTableSize, kMaxLayers, GL_RGBA, GL_FLOAT, tables.data());

        glBindFramebuffer(GL_FRAMEBUFFER, resultTarget.id());
        glViewport(0, 0, width, height);
        glUseProgram(raycastProgram.id());
        glUniform3fv(0, 1, glm::value_ptr(frame.rays.eye));
        glUniform3fv(1, 1, glm::value_ptr(frame.rays.right));
        glUniform3fv(2, 1, glm::value_ptr(frame.rays.up));
        glUniform3fv(3, 1, glm::value_ptr(frame.rays.forward));
        glUniform2f(4, static_cast<float>(width), static_cast<float>(height));
        glUniform2f(5, frame.rays.tanHalfFovY, frame.rays.aspect);
        glUniform1f(6, frame.stepSize);
        glUniform1i(7, static_cast<GLint>(frame.layers.size()));
        glBindBufferBase(GL_UNIFORM_BUFFER, 0, layerBlock.id());
        glBindTextureUnit(0, meshColour.id());
        glBindTextureUnit(1, meshDistance.id());
        glBindTextureUnit(2, transferTables.id());
        glBindVertexArray(emptyVao.id());
        glDrawArrays(GL_TRIANGLES, 0, 3);
    }
};

GlRenderer::GlRenderer() : impl_(std::make_unique<Impl>()) {
    impl_->meshProgram = buildFromLibrary("mesh.vert", "mesh.frag");
    impl_->raycastProgram = buildFromLibrary("fullscreen.vert", "raycast.frag");
    impl_->emptyVao = gl::createVertexArray();
    impl_->layerBlock = gl::createBuffer();
    glNamedBufferStorage(impl_->layerBlock.id(), sizeof(GlLayer) * kMaxLayers, nullptr, GL_DYNAMIC_STORAGE_BIT);
    impl_->transferTables = gl::createTexture(GL_TEXTURE_2D);
    glTextureStorage2D(impl_->transferTables.id(), 1, GL_RGBA32F, kTransferTableSize, kMaxLayers);
    glTextureParameteri(impl_->transferTables.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTextureParameteri(impl_->transferTables.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(impl_->transferTables.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTextureParameteri(impl_->transferTables.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    for (gl::Query& q : impl_->queries) q = gl::createQuery(GL_TIME_ELAPSED);
    gl::checkGlError("creating the renderer");
}

GlRenderer::~GlRenderer() = default;

void GlRenderer::render(const FrameSetup& frame) {
    Impl& r = *impl_;
    r.resize(frame.width, frame.height);
    r.syncResources(frame);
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

unsigned GlRenderer::resultFramebuffer() const noexcept { return impl_->resultTarget.id(); }

void GlRenderer::setTimingEnabled(bool enabled) noexcept { impl_->timing = enabled; }

PassTimings GlRenderer::lastTimings() const noexcept { return impl_->timings; }

Image renderHeadless(const FrameSetup& frame) {
    EglContext context;
    GlRenderer renderer;
    renderer.render(frame);
    return renderer.readImage();
}

}  // namespace bauvox::render
