#include "bauvox/render/GlRenderer.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <glm/common.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "GlFunctions.hpp"
#include "RaycastProgram.hpp"
#include "ShaderLibrary.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/render/EglContext.hpp"
#include "bauvox/render/Gradient.hpp"
#include "gl/Handle.hpp"
#include "gl/ProgramBuilder.hpp"

namespace bauvox::render {

namespace {

/// std140 mirror of `Layer` in shaders/raycast/layers.glsl.
struct GlLayer {
    glm::mat4 buildingToIndex;
    glm::mat4 buildingToLocal;
    glm::mat4 normalMatrix;
    glm::vec4 dims;
    glm::vec4 valueMap;
    glm::ivec4 info;
    glm::ivec4 conditionRange;
    glm::vec4 subsetMin, subsetMax;
    glm::vec4 cutPosition;
    glm::ivec4 cutEnabled;
    glm::vec4 thresholds;
    glm::vec4 surfaceColour, surfaceTerms;
    glm::vec4 opaqueColour, opaqueTerms;
};
static_assert(sizeof(GlLayer) == 3 * 64 + 13 * 16, "GlLayer must match the std140 layout of Layer");

/// std140 mirror of ClipBlock in shaders/raycast/masks.glsl.
struct GlClip {
    glm::vec4 planes[kMaxClipPlanes];
    glm::ivec4 planeInfo[kMaxClipPlanes];
    glm::vec4 boxMin, boxMax;
    glm::ivec4 boxInfo;
    glm::ivec4 counts;
};

/// std140 mirror of `Condition` in shaders/raycast/masks.glsl.
struct GlCondition {
    glm::ivec4 info;
    glm::vec4 range;
};

// Bits of Layer.info.y.
constexpr int kLayerDrawn = 1, kLayerLighting = 2, kLayerSubset = 4;

/// Side of the blocks, in grid cells, whose value ranges let the maximum and minimum modes skip
/// samples that cannot change the result; the shaders see it as SKIP_BLOCK (shaders/raycast/layers.glsl).
constexpr int kSkipBlock = 8;

/// The #defines every shader sees: limits and the RenderMode numbers (MODE_ACCUMULATION, ...).
std::string sharedDefines() {
    std::string d = "#define MAX_LAYERS " + std::to_string(kMaxLayers) + "\n" +
                    "#define SKIP_BLOCK " + std::to_string(kSkipBlock) + ".0\n" +
                    "#define TRANSFER_TABLE_SIZE " + std::to_string(kTransferTableSize) + "\n" +
                    "#define MAX_SAMPLES " + std::to_string(kMaxSamplesPerRay) + "\n" +
                    "#define SEE_THROUGH_OPACITY " + std::to_string(Mesh::kSeeThroughOpacity) + "\n" +
                    "#define MAX_CLIP_PLANES " + std::to_string(kMaxClipPlanes) + "\n" +
                    "#define MAX_CONDITIONS " + std::to_string(kMaxConditions) + "\n" +
                    "#define NO_HIT " + std::to_string(kNoHit) + "\n" +
                    "#define LAYER_DRAWN " + std::to_string(kLayerDrawn) + "\n" +
                    "#define LAYER_LIGHTING " + std::to_string(kLayerLighting) + "\n" +
                    "#define LAYER_SUBSET " + std::to_string(kLayerSubset) + "\n" +
                    "#define COMPOSITING_MERGE " + std::to_string(static_cast<int>(Compositing::Merge)) + "\n" +
                    "#define COMPOSITING_INTERLEAVED " + std::to_string(static_cast<int>(Compositing::Interleaved)) + "\n";
    for (RenderMode mode : allRenderModes()) {
        std::string name(renderModeName(mode));
        for (char& c : name) c = c == '-' ? '_' : static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
        d += "#define MODE_" + name + " " + std::to_string(static_cast<int>(mode)) + "\n";
    }
    return d;
}

gl::Program buildFromLibrary(const std::string& vertex, const std::string& fragment,
                             const std::map<std::string, std::string>& insertions = {}) {
    const std::string defines = sharedDefines();
    return gl::buildProgram({{GL_VERTEX_SHADER, vertex, ShaderLibrary::load(vertex, defines)},
                             {GL_FRAGMENT_SHADER, fragment, ShaderLibrary::load(fragment, defines, insertions)}});
}

/// The GPU copy of one time step of a volume.
struct VolumeTexture {
    std::shared_ptr<const Volume> keepAlive;
    gl::Texture texture;
    /// Multiplies the filtered texel to give the data value (normalised integer formats).
    float valueScale = 1.0f;
    /// The gradient, made when a lit mode first needs it.
    gl::Texture gradient;
    /// The value range of each block of kSkipBlock^3 cells, made when a maximum or minimum layer
    /// first needs it (empty-space skipping, see blockRanges).
    gl::Texture blocks;
    /// The same ranges on the CPU (to decide whether skipping pays under a transfer function).
    std::vector<glm::vec2> blockValues;
};

/// Minimum and maximum data value over the voxels each trilinear sample in block b (the cells
/// [b kSkipBlock, (b + 1) kSkipBlock] on each axis) can reach, widened by one voxel on every side so
/// that rounding at a block's faces never matters; NaN voxels are ignored (a block of only NaN has
/// the empty range +inf, -inf). Row-major like the volume, blocks along x fastest.
std::vector<glm::vec2> blockRanges(const Volume& volume, std::size_t step, const std::array<int, 3>& blocks) {
    const Dims3& d = volume.dims();
    std::vector<glm::vec2> out(static_cast<std::size_t>(blocks[0]) * static_cast<std::size_t>(blocks[1]) *
                                   static_cast<std::size_t>(blocks[2]),
                               glm::vec2(std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity()));
    visitScalarType(volume.scalarType(), [&]<class T>(T) {
        const auto values = volume.values<T>(step);
        const std::size_t nx = d[0], ny = d[1], nz = d[2];
        const auto range = [&](int b, std::size_t n, std::size_t& first, std::size_t& last) {
            const long lo = static_cast<long>(b) * kSkipBlock - 1;
            const long hi = static_cast<long>(b + 1) * kSkipBlock + 1;
            first = static_cast<std::size_t>(std::max(0L, lo));
            last = static_cast<std::size_t>(std::min(static_cast<long>(n) - 1, hi));
        };
        for (int bz = 0; bz < blocks[2]; ++bz) {
            std::size_t z0, z1;
            range(bz, nz, z0, z1);
            for (int by = 0; by < blocks[1]; ++by) {
                std::size_t y0, y1;
                range(by, ny, y0, y1);
                for (int bx = 0; bx < blocks[0]; ++bx) {
                    std::size_t x0, x1;
                    range(bx, nx, x0, x1);
                    float lo = std::numeric_limits<float>::infinity(), hi = -lo;
                    for (std::size_t z = z0; z <= z1; ++z) {
                        for (std::size_t y = y0; y <= y1; ++y) {
                            const T* row = values.data() + (z * ny + y) * nx;
                            for (std::size_t x = x0; x <= x1; ++x) {
                                const auto v = static_cast<float>(row[x]);
                                if (v == v) {  // not NaN
                                    lo = std::min(lo, v);
                                    hi = std::max(hi, v);
                                }
                            }
                        }
                    }
                    out[(static_cast<std::size_t>(bz) * static_cast<std::size_t>(blocks[1]) + static_cast<std::size_t>(by)) *
                            static_cast<std::size_t>(blocks[0]) + static_cast<std::size_t>(bx)] = glm::vec2(lo, hi);
                }
            }
        }
    });
    return out;
}

/// The block value ranges of a time step (blockRanges) into @p out, and as an RG32F texture
/// (texelFetch only).
void uploadBlockRanges(const Volume& volume, std::size_t step, VolumeTexture& out) {
    const Dims3& d = volume.dims();
    std::array<int, 3> blocks{};
    for (int a = 0; a < 3; ++a) {
        blocks[static_cast<std::size_t>(a)] = std::max<int>(1, static_cast<int>((d[static_cast<std::size_t>(a)] - 1 + kSkipBlock - 1) / kSkipBlock));
    }
    out.blockValues = blockRanges(volume, step, blocks);
    const std::vector<glm::vec2>& ranges = out.blockValues;
    gl::Texture tex = gl::createTexture(GL_TEXTURE_3D);
    glTextureStorage3D(tex.id(), 1, GL_RG32F, blocks[0], blocks[1], blocks[2]);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTextureSubImage3D(tex.id(), 0, 0, 0, 0, blocks[0], blocks[1], blocks[2], GL_RG, GL_FLOAT, ranges.data());
    glTextureParameteri(tex.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(tex.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl::checkGlError("uploading block value ranges");
    out.blocks = std::move(tex);
}

/// Cloud layers skip empty space when at least this share of the volume's blocks is transparent
/// under the layer's transfer function; below it the check per sample costs more than it saves
/// (measured on llvmpipe: about a third more time per sample when nothing is skipped).
constexpr double kSkipWorthwhileShare = 0.25;

/// Maximum and minimum layers skip on volumes of at least this many voxels: the blocks that cannot
/// beat a ray's extreme come after it has met the volume's high values, so the saving grows with the
/// length of the rays while the check costs the same per sample. Measured on llvmpipe at 512 x 512
/// (docs/performance.md): 10-15% faster on a 256^3 volume, about 5% on 128^3, 10% slower on the
/// ventilated room's 99 x 79 x 59.
constexpr std::uint64_t kSkipWorthwhileVoxels = 2'000'000;

/// The share of @p tex's blocks that @p layer's transfer table makes fully transparent (the CPU
/// mirror of transparentRange in shaders/raycast/layers.glsl; @p opaqueFrom is the layer's row).
double transparentBlockShare(const VolumeTexture& tex, const LayerSetup& layer, const float* opaqueFrom) {
    if (tex.blockValues.empty()) return 0.0;
    const float scale = 1.0f / (layer.rangeMax - layer.rangeMin);
    std::size_t transparent = 0;
    for (const glm::vec2& range : tex.blockValues) {
        const glm::vec2 x = glm::clamp((range - layer.rangeMin) * scale, 0.0f, 1.0f) * static_cast<float>(kTransferTableSize - 1);
        const int first = static_cast<int>(std::floor(x.x));
        const int last = static_cast<int>(std::ceil(x.y));
        if (opaqueFrom[first] > static_cast<float>(last)) ++transparent;
    }
    return static_cast<double>(transparent) / static_cast<double>(tex.blockValues.size());
}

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

/// The GPU copy of a time step's gradient (computeGradient) as a half-float RGBA texture.
gl::Texture uploadGradient(const Volume& volume, std::size_t step) {
    const std::vector<glm::vec3> gradient = computeGradient(volume, step);
    const Dims3& d = volume.dims();
    const auto nx = static_cast<GLsizei>(d[0]), ny = static_cast<GLsizei>(d[1]), nz = static_cast<GLsizei>(d[2]);
    gl::Texture tex = gl::createTexture(GL_TEXTURE_3D);
    glTextureStorage3D(tex.id(), 1, GL_RGBA16F, nx, ny, nz);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    const std::size_t slice = static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
    for (GLsizei z = 0; z < nz; ++z) {
        glTextureSubImage3D(tex.id(), 0, 0, 0, z, nx, ny, 1, GL_RGB, GL_FLOAT, gradient.data() + static_cast<std::size_t>(z) * slice);
    }
    glTextureParameteri(tex.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTextureParameteri(tex.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    for (GLenum wrap : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R}) glTextureParameteri(tex.id(), wrap, GL_CLAMP_TO_EDGE);
    gl::checkGlError("uploading a gradient texture");
    return tex;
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
    /// Ray-casting programs by their generated layer code (generateLayerCode): one per frame configuration.
    std::map<std::string, gl::Program> raycastPrograms;
    gl::VertexArray emptyVao;
    gl::Buffer layerBlock, clipBlock, conditionBlock;
    gl::Texture transferTables;
    gl::Texture opaqueFromTables;
    std::vector<bool> skippingUsed;
    bool emptySpaceSkipping = true;
    /// Bound to the gradient samplers of layers without a gradient (every sampler needs a texture).
    gl::Texture dummyGradient;

    // Off-screen targets, recreated when the frame size changes.
    int width = 0, height = 0;
    gl::Texture meshColour, meshDistance, meshDepth, result, resultDistance, resultDepth;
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
        resultDistance = makeTarget(GL_R32F, w, h);
        resultDepth = makeTarget(GL_DEPTH_COMPONENT32F, w, h);
        meshTarget = gl::createFramebuffer();
        glNamedFramebufferTexture(meshTarget.id(), GL_COLOR_ATTACHMENT0, meshColour.id(), 0);
        glNamedFramebufferTexture(meshTarget.id(), GL_COLOR_ATTACHMENT1, meshDistance.id(), 0);
        glNamedFramebufferTexture(meshTarget.id(), GL_DEPTH_ATTACHMENT, meshDepth.id(), 0);
        const GLenum buffers[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};
        glNamedFramebufferDrawBuffers(meshTarget.id(), 2, buffers);
        resultTarget = gl::createFramebuffer();
        glNamedFramebufferTexture(resultTarget.id(), GL_COLOR_ATTACHMENT0, result.id(), 0);
        glNamedFramebufferTexture(resultTarget.id(), GL_COLOR_ATTACHMENT1, resultDistance.id(), 0);
        glNamedFramebufferTexture(resultTarget.id(), GL_DEPTH_ATTACHMENT, resultDepth.id(), 0);
        glNamedFramebufferDrawBuffers(resultTarget.id(), 2, buffers);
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
        for (const LayerSetup& layer : frame.layers) {
            VolumeTexture& tex = kept.at({layer.volume.get(), layer.timeStep});
            if (layer.needsGradient && !tex.gradient) tex.gradient = uploadGradient(*layer.volume, layer.timeStep);
            const bool skips = layer.mode == RenderMode::Maximum || layer.mode == RenderMode::Minimum || layer.mode == RenderMode::Cloud;
            if (skips && !tex.blocks) uploadBlockRanges(*layer.volume, layer.timeStep, tex);
        }
        volumes = std::move(kept);
    }

    void uploadClipping(const FrameSetup& frame) {
        GlClip clip{};
        const ClipSetup& c = frame.clipping;
        for (std::size_t p = 0; p < c.planes.size(); ++p) {
            clip.planes[p] = c.planes[p];
            clip.planeInfo[p] = glm::ivec4(c.planeClipsModel[p], 0, 0, 0);
        }
        clip.boxMin = glm::vec4(c.boxMin, 0.0f);
        clip.boxMax = glm::vec4(c.boxMax, 0.0f);
        clip.boxInfo = glm::ivec4(c.boxEnabled ? 1 : 0, c.boxRemovesInside ? 1 : 0, c.boxClipsModel ? 1 : 0, 0);
        clip.counts = glm::ivec4(static_cast<int>(c.planes.size()), 0, 0, 0);
        glNamedBufferSubData(clipBlock.id(), 0, sizeof(clip), &clip);
        glBindBufferBase(GL_UNIFORM_BUFFER, 1, clipBlock.id());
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
        glUniform4fv(4, 1, glm::value_ptr(frame.meshMaterial.terms));
        glUniform4f(5, frame.meshMaterial.colour.r, frame.meshMaterial.colour.g, frame.meshMaterial.colour.b,
                    frame.meshMaterial.overrideColour ? 1.0f : 0.0f);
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

    GLuint raycastProgram(const FrameSetup& frame, const std::vector<bool>& skipEmptySpace = {}) {
        std::string code = generateLayerCode(frame, skipEmptySpace);
        auto it = raycastPrograms.find(code);
        if (it == raycastPrograms.end()) {
            // Configurations come and go as the user switches modes; keep the cache small.
            if (raycastPrograms.size() >= 32) raycastPrograms.clear();
            it = raycastPrograms.emplace(code, buildFromLibrary("fullscreen.vert", "raycast.frag", {{"layers", code}})).first;
        }
        return it->second.id();
    }

    void drawVolumes(const FrameSetup& frame) {
        std::array<GlLayer, kMaxLayers> block{};
        std::array<GlCondition, kMaxConditions> conditions{};
        std::vector<glm::vec4> tables(static_cast<std::size_t>(kTransferTableSize * kMaxLayers), glm::vec4(0.0f));
        int conditionCount = 0;
        for (std::size_t i = 0; i < frame.layers.size(); ++i) {
            const LayerSetup& l = frame.layers[i];
            const VolumeTexture& tex = volumes.at({l.volume.get(), l.timeStep});
            GlLayer& g = block[i];
            g.buildingToIndex = l.buildingToIndex;
            g.buildingToLocal = l.buildingToLocal;
            g.normalMatrix = glm::mat4(l.normalMatrix);
            g.dims = glm::vec4(l.dims, l.cloudReferenceStep);
            g.valueMap = glm::vec4(tex.valueScale, l.rangeMin, 1.0f / (l.rangeMax - l.rangeMin), l.accumulationScale);
            const int flags = (l.drawn ? kLayerDrawn : 0) | (l.cloudLighting ? kLayerLighting : 0) | (l.hasSubset ? kLayerSubset : 0);
            g.info = glm::ivec4(static_cast<int>(l.mode), flags, static_cast<int>(l.clipMask), l.maxHits);
            g.conditionRange = glm::ivec4(conditionCount, static_cast<int>(l.conditions.size()), 0, 0);
            for (const ConditionSetup& c : l.conditions) {
                conditions[static_cast<std::size_t>(conditionCount++)] = {glm::ivec4(c.source, c.passOutside ? 1 : 0, 0, 0),
                                                                          glm::vec4(c.min, c.max, 0.0f, 0.0f)};
            }
            g.subsetMin = glm::vec4(l.subsetMin, 0.0f);
            g.subsetMax = glm::vec4(l.subsetMax, 0.0f);
            g.cutPosition = glm::vec4(l.cutPosition, 0.0f);
            g.cutEnabled = glm::ivec4(l.cutEnabled[0], l.cutEnabled[1], l.cutEnabled[2], 0);
            g.thresholds = glm::vec4(l.surface.threshold, l.opaqueSurface.threshold, 0.0f, 0.0f);
            g.surfaceColour = glm::vec4(l.surface.colour, l.surface.opacity);
            g.surfaceTerms = l.surface.terms;
            g.opaqueColour = glm::vec4(l.opaqueSurface.colour, l.opaqueSurface.opacity);
            g.opaqueTerms = l.opaqueSurface.terms;
            std::copy(l.transferTable.begin(), l.transferTable.end(), tables.begin() + static_cast<std::ptrdiff_t>(i * kTransferTableSize));
            glBindTextureUnit(3 + static_cast<GLuint>(i), tex.texture.id());
            glBindTextureUnit(3 + kMaxLayers + static_cast<GLuint>(i), tex.gradient ? tex.gradient.id() : dummyGradient.id());
            glBindTextureUnit(3 + 2 * kMaxLayers + static_cast<GLuint>(i), tex.blocks ? tex.blocks.id() : dummyGradient.id());
        }
        for (std::size_t i = frame.layers.size(); i < static_cast<std::size_t>(kMaxLayers); ++i) {
            glBindTextureUnit(3 + kMaxLayers + static_cast<GLuint>(i), dummyGradient.id());
            glBindTextureUnit(3 + 2 * kMaxLayers + static_cast<GLuint>(i), dummyGradient.id());
        }
        glNamedBufferSubData(layerBlock.id(), 0, sizeof(block), block.data());
        glNamedBufferSubData(conditionBlock.id(), 0, sizeof(conditions), conditions.data());
        glTextureSubImage2D(transferTables.id(), 0, 0, 0, kTransferTableSize, kMaxLayers, GL_RGBA, GL_FLOAT, tables.data());
        // For empty-space skipping: per entry, the first entry from there on that is not transparent.
        std::vector<float> opaqueFrom(static_cast<std::size_t>(kTransferTableSize * kMaxLayers), static_cast<float>(kTransferTableSize));
        for (std::size_t i = 0; i < frame.layers.size(); ++i) {
            float next = static_cast<float>(kTransferTableSize);
            for (int j = kTransferTableSize - 1; j >= 0; --j) {
                const std::size_t at = i * kTransferTableSize + static_cast<std::size_t>(j);
                if (tables[at].a > 0.0f) next = static_cast<float>(j);
                opaqueFrom[at] = next;
            }
        }
        glTextureSubImage2D(opaqueFromTables.id(), 0, 0, 0, kTransferTableSize, kMaxLayers, GL_RED, GL_FLOAT, opaqueFrom.data());
        std::vector<bool> skipEmptySpace(frame.layers.size(), false);
        for (std::size_t i = 0; i < frame.layers.size() && emptySpaceSkipping; ++i) {
            const LayerSetup& l = frame.layers[i];
            if (l.mode == RenderMode::Maximum || l.mode == RenderMode::Minimum) {
                skipEmptySpace[i] = l.volume->voxelCount() >= kSkipWorthwhileVoxels;
            } else if (l.mode == RenderMode::Cloud) {
                const VolumeTexture& tex = volumes.at({l.volume.get(), l.timeStep});
                skipEmptySpace[i] = transparentBlockShare(tex, l, opaqueFrom.data() + i * kTransferTableSize) >= kSkipWorthwhileShare;
            }
        }

        glBindFramebuffer(GL_FRAMEBUFFER, resultTarget.id());
        glViewport(0, 0, width, height);
        // The pass writes every pixel's depth (gl_FragDepth); the test must be on for the write.
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_ALWAYS);
        glUseProgram(raycastProgram(frame, skipEmptySpace));
        skippingUsed = std::move(skipEmptySpace);
        glUniform3fv(0, 1, glm::value_ptr(frame.rays.eye));
        glUniform3fv(1, 1, glm::value_ptr(frame.rays.right));
        glUniform3fv(2, 1, glm::value_ptr(frame.rays.up));
        glUniform3fv(3, 1, glm::value_ptr(frame.rays.forward));
        glUniform2f(4, static_cast<float>(width), static_cast<float>(height));
        glUniform2f(5, frame.rays.tanHalfFovY, frame.rays.aspect);
        glUniform1f(6, frame.stepSize);
        glUniform3fv(8, 1, glm::value_ptr(frame.lighting.towardsLight));
        glUniform3f(9, frame.lighting.ambient, frame.lighting.diffuse, frame.lighting.headlight ? 1.0f : 0.0f);
        glUniformMatrix4fv(11, 1, GL_FALSE, glm::value_ptr(frame.viewProjection));
        glBindBufferBase(GL_UNIFORM_BUFFER, 0, layerBlock.id());
        glBindBufferBase(GL_UNIFORM_BUFFER, 2, conditionBlock.id());
        glBindTextureUnit(0, meshColour.id());
        glBindTextureUnit(1, meshDistance.id());
        glBindTextureUnit(2, transferTables.id());
        glBindTextureUnit(3 + 3 * kMaxLayers, opaqueFromTables.id());
        glBindVertexArray(emptyVao.id());
        glDrawArrays(GL_TRIANGLES, 0, 3);
        glDepthFunc(GL_LESS);
        glDisable(GL_DEPTH_TEST);
    }
};

GlRenderer::GlRenderer() : impl_(std::make_unique<Impl>()) {
    impl_->meshProgram = buildFromLibrary("mesh.vert", "mesh.frag");
    // The ray-casting program is built per frame configuration; build the empty one now so a
    // broken shader shows at once.
    impl_->raycastProgram(FrameSetup{});
    impl_->emptyVao = gl::createVertexArray();
    GLint units = 0;
    glGetIntegerv(GL_MAX_TEXTURE_IMAGE_UNITS, &units);
    if (units < 4 + 3 * kMaxLayers) {
        throw Error("the GPU offers " + std::to_string(units) + " fragment texture units; bauvox needs " +
                    std::to_string(4 + 3 * kMaxLayers) + " for " + std::to_string(kMaxLayers) + " layers");
    }
    impl_->layerBlock = gl::createBuffer();
    glNamedBufferStorage(impl_->layerBlock.id(), sizeof(GlLayer) * kMaxLayers, nullptr, GL_DYNAMIC_STORAGE_BIT);
    impl_->clipBlock = gl::createBuffer();
    glNamedBufferStorage(impl_->clipBlock.id(), sizeof(GlClip), nullptr, GL_DYNAMIC_STORAGE_BIT);
    impl_->conditionBlock = gl::createBuffer();
    glNamedBufferStorage(impl_->conditionBlock.id(), sizeof(GlCondition) * kMaxConditions, nullptr, GL_DYNAMIC_STORAGE_BIT);
    impl_->dummyGradient = gl::createTexture(GL_TEXTURE_3D);
    glTextureStorage3D(impl_->dummyGradient.id(), 1, GL_RGBA16F, 1, 1, 1);
    impl_->transferTables = gl::createTexture(GL_TEXTURE_1D_ARRAY);  // one table per layer: filtered along the table only
    glTextureStorage2D(impl_->transferTables.id(), 1, GL_RGBA32F, kTransferTableSize, kMaxLayers);
    glTextureParameteri(impl_->transferTables.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTextureParameteri(impl_->transferTables.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTextureParameteri(impl_->transferTables.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    impl_->opaqueFromTables = gl::createTexture(GL_TEXTURE_1D_ARRAY);
    glTextureStorage2D(impl_->opaqueFromTables.id(), 1, GL_R32F, kTransferTableSize, kMaxLayers);
    glTextureParameteri(impl_->opaqueFromTables.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(impl_->opaqueFromTables.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    for (gl::Query& q : impl_->queries) q = gl::createQuery(GL_TIME_ELAPSED);
    gl::checkGlError("creating the renderer");
}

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
    r.uploadClipping(frame);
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

const std::vector<bool>& GlRenderer::lastEmptySpaceSkipping() const noexcept { return impl_->skippingUsed; }

void GlRenderer::setEmptySpaceSkipping(bool enabled) noexcept { impl_->emptySpaceSkipping = enabled; }

void GlRenderer::setTimingEnabled(bool enabled) noexcept { impl_->timing = enabled; }

PassTimings GlRenderer::lastTimings() const noexcept { return impl_->timings; }

Image renderHeadless(const FrameSetup& frame) {
    EglContext context;
    GlRenderer renderer;
    renderer.render(frame);
    return renderer.readImage();
}

}  // namespace bauvox::render
