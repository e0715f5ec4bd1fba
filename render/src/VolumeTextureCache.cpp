#include "VolumeTextureCache.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <set>
#include <limits>
#include <string>

#include "ShaderInterface.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/render/Gradient.hpp"
#include "gl/ProgramBuilder.hpp"

namespace bauvox::render {

namespace {

/// Minimum and maximum data value over the voxels each trilinear sample in block b (the cells
/// [b shader::kSkipBlock, (b + 1) shader::kSkipBlock] on each axis) can reach, widened by one voxel on every side so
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
            const long lo = static_cast<long>(b) * shader::kSkipBlock - 1;
            const long hi = static_cast<long>(b + 1) * shader::kSkipBlock + 1;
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

/// The block grid of @p volume: ceil((n - 1) / kSkipBlock) blocks per axis, at least 1.
std::array<int, 3> blockGrid(const Volume& volume) {
    const Dims3& d = volume.dims();
    std::array<int, 3> blocks{};
    for (std::size_t a = 0; a < 3; ++a) {
        blocks[a] = std::max<int>(1, static_cast<int>((d[a] - 1 + shader::kSkipBlock - 1) / shader::kSkipBlock));
    }
    return blocks;
}

/// The GL formats of a texture of @p type with @p channels channels (1: one step, 2: two blended).
struct TexelFormat {
    GLenum internal;
    GLenum format;
    GLenum type;
    std::size_t bytesPerChannel;
    float valueScale;
};

TexelFormat texelFormat(ScalarType type, int channels) {
    const bool two = channels == 2;
    // 8- and 16-bit integers keep their size on the GPU as normalised formats (linear filtering of
    // those interpolates the integer values exactly as the CPU does); everything else becomes float.
    switch (type) {
        case ScalarType::UInt8: return {two ? GLenum(GL_RG8) : GLenum(GL_R8), two ? GLenum(GL_RG) : GLenum(GL_RED), GL_UNSIGNED_BYTE, 1, 255.0f};
        case ScalarType::UInt16: return {two ? GLenum(GL_RG16) : GLenum(GL_R16), two ? GLenum(GL_RG) : GLenum(GL_RED), GL_UNSIGNED_SHORT, 2, 65535.0f};
        case ScalarType::Float32:
        case ScalarType::Int8:
        case ScalarType::Int16:
        case ScalarType::UInt32:
        case ScalarType::Int32:
        case ScalarType::Float64: return {two ? GLenum(GL_RG32F) : GLenum(GL_R32F), two ? GLenum(GL_RG) : GLenum(GL_RED), GL_FLOAT, 4, 1.0f};
    }
    return {GL_R32F, GL_RED, GL_FLOAT, 4, 1.0f};
}

/// True when the step's bytes are the texture's texels as they are (one step of a native format).
bool uploadsAsStored(ScalarType type, int channels) {
    return channels == 1 && (type == ScalarType::UInt8 || type == ScalarType::UInt16 || type == ScalarType::Float32);
}

}  // namespace

namespace {

/// Texels of @p volume's step (and blendStep, interleaved) converted to @p Out.
template <class Out> std::vector<std::byte> convertedTexels(const Volume& volume, std::size_t step, std::size_t blendStep, int channels) {
    const std::size_t n = static_cast<std::size_t>(volume.voxelCount());
    std::vector<std::byte> bytes(n * static_cast<std::size_t>(channels) * sizeof(Out));
    Out* out = reinterpret_cast<Out*>(bytes.data());
    visitScalarType(volume.scalarType(), [&]<class T>(T) {
        const auto first = volume.values<T>(step);
        const auto second = volume.values<T>(blendStep);
        for (std::size_t i = 0; i < n; ++i) {
            out[i * static_cast<std::size_t>(channels)] = static_cast<Out>(first[i]);
            if (channels == 2) out[i * 2 + 1] = static_cast<Out>(second[i]);
        }
    });
    return bytes;
}

/// The block value ranges of the step(s) of @p key: for two steps the union of both (a blend lies
/// between its two values).
std::vector<glm::vec2> keyBlockRanges(const Volume& v, const VolumeTextureKey& key) {
    const std::array<int, 3> blocks = blockGrid(v);
    std::vector<glm::vec2> out = blockRanges(v, key.step, blocks);
    if (key.blendStep != key.step) {
        const std::vector<glm::vec2> other = blockRanges(v, key.blendStep, blocks);
        for (std::size_t b = 0; b < other.size(); ++b) out[b] = glm::vec2(std::min(out[b].x, other[b].x), std::max(out[b].y, other[b].y));
    }
    return out;
}

/// The CPU work for @p layer's texture: converted texels, and the gradient and block ranges when
/// its mode needs them. Thread-safe (reads the volume only; its range cache locks).
StagedTexture stage(const LayerSetup& layer) {
    StagedTexture out;
    out.volume = layer.volume;
    out.key = textureKey(layer);
    const Volume& v = *layer.volume;
    const int channels = out.key.blendStep != out.key.step ? 2 : 1;
    if (!uploadsAsStored(v.scalarType(), channels)) {
        switch (v.scalarType()) {
            case ScalarType::UInt8: out.texels = convertedTexels<std::uint8_t>(v, out.key.step, out.key.blendStep, channels); break;
            case ScalarType::UInt16: out.texels = convertedTexels<std::uint16_t>(v, out.key.step, out.key.blendStep, channels); break;
            case ScalarType::Float32:
            case ScalarType::Int8:
            case ScalarType::Int16:
            case ScalarType::UInt32:
            case ScalarType::Int32:
            case ScalarType::Float64: out.texels = convertedTexels<float>(v, out.key.step, out.key.blendStep, channels); break;
        }
    }
    if (layer.needsGradient) {
        out.gradient = computeGradient(v, layer.gradientStep);
        out.gradientStep = layer.gradientStep;
    }
    if (traits(layer.mode).skipping != EmptySpaceSkipping::None) out.blocks = keyBlockRanges(v, out.key);
    return out;
}

/// The block value ranges as an RG32F texture (texelFetch only).
gl::Texture uploadBlocks(const Volume& volume, const std::vector<glm::vec2>& ranges) {
    const std::array<int, 3> blocks = blockGrid(volume);
    gl::Texture tex = gl::createTexture(GL_TEXTURE_3D);
    glTextureStorage3D(tex.id(), 1, GL_RG32F, blocks[0], blocks[1], blocks[2]);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTextureSubImage3D(tex.id(), 0, 0, 0, 0, blocks[0], blocks[1], blocks[2], GL_RG, GL_FLOAT, ranges.data());
    glTextureParameteri(tex.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(tex.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl::checkGlError("uploading block value ranges");
    return tex;
}

/// A gradient (computeGradient) as a half-float RGBA texture.
gl::Texture uploadGradient(const Volume& volume, const std::vector<glm::vec3>& gradient) {
    const Dims3& d = volume.dims();
    const auto nx = static_cast<GLsizei>(d[0]), ny = static_cast<GLsizei>(d[1]), nz = static_cast<GLsizei>(d[2]);
    gl::Texture tex = gl::createTexture(GL_TEXTURE_3D);
    glTextureStorage3D(tex.id(), 1, GL_RGBA16F, nx, ny, nz);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTextureSubImage3D(tex.id(), 0, 0, 0, 0, nx, ny, nz, GL_RGB, GL_FLOAT, gradient.data());
    glTextureParameteri(tex.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTextureParameteri(tex.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    for (GLenum wrap : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R}) glTextureParameteri(tex.id(), wrap, GL_CLAMP_TO_EDGE);
    gl::checkGlError("uploading a gradient texture");
    return tex;
}

/// The GL half: the texture of @p staged's step (one channel) or steps (red and green), with its
/// gradient and block ranges when staged. @throws Error when the volume exceeds the GPU's 3D texture size.
VolumeTexture upload(StagedTexture staged) {
    const Volume& volume = *staged.volume;
    GLint maxSize = 0;
    glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &maxSize);
    const Dims3& d = volume.dims();
    for (std::uint64_t n : d) {
        if (n > static_cast<std::uint64_t>(maxSize)) {
            throw Error("volume \"" + volume.name() + "\" (" + std::to_string(d[0]) + " x " + std::to_string(d[1]) +
                        " x " + std::to_string(d[2]) + ") exceeds the GPU's 3D texture size of " + std::to_string(maxSize));
        }
    }
    const int channels = staged.key.blendStep != staged.key.step ? 2 : 1;
    const TexelFormat f = texelFormat(volume.scalarType(), channels);
    VolumeTexture out;
    out.keepAlive = staged.volume;
    out.valueScale = f.valueScale;
    out.texture = gl::createTexture(GL_TEXTURE_3D);
    const GLuint tex = out.texture.id();
    const auto nx = static_cast<GLsizei>(d[0]), ny = static_cast<GLsizei>(d[1]), nz = static_cast<GLsizei>(d[2]);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTextureStorage3D(tex, 1, f.internal, nx, ny, nz);
    const void* texels = staged.texels.empty() ? static_cast<const void*>(volume.bytes(staged.key.step).data())
                                               : static_cast<const void*>(staged.texels.data());
    glTextureSubImage3D(tex, 0, 0, 0, 0, nx, ny, nz, f.format, f.type, texels);
    glTextureParameteri(tex, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTextureParameteri(tex, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    for (GLenum wrap : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R}) {
        glTextureParameteri(tex, wrap, GL_CLAMP_TO_EDGE);
    }
    gl::checkGlError("uploading a volume texture");
    if (staged.gradient) {
        out.gradient = uploadGradient(volume, *staged.gradient);
        out.gradientStep = staged.gradientStep;
    }
    if (staged.blocks) {
        out.blocks = uploadBlocks(volume, *staged.blocks);
        out.blockValues = std::move(*staged.blocks);
    }
    return out;
}

}  // namespace

VolumeTextureKey textureKey(const LayerSetup& layer) noexcept {
    return {layer.volume.get(), layer.timeStep, layer.blended() ? layer.blendStep : layer.timeStep};
}

VolumeTextureCache::VolumeTextureCache() = default;

VolumeTextureCache::~VolumeTextureCache() {
    // Workers read volumes the futures keep alive; wait for them before the textures go.
    for (auto& [key, job] : pending_) {
        if (job.valid()) job.wait();
    }
}

void VolumeTextureCache::sync(const FrameSetup& frame) {
    // Keep the textures of the volumes this frame shows (already resident, or uploaded ahead);
    // upload the missing ones; drop the rest, so only this frame's steps stay on the GPU.
    std::map<VolumeTextureKey, VolumeTexture> kept;
    for (const LayerSetup& layer : frame.layers) {
        const VolumeTextureKey key = textureKey(layer);
        if (kept.count(key)) continue;
        if (auto it = textures_.find(key); it != textures_.end()) {
            kept.emplace(key, std::move(it->second));
        } else if (auto ahead = ahead_.find(key); ahead != ahead_.end()) {
            kept.emplace(key, std::move(ahead->second));
            ahead_.erase(ahead);
            ++aheadHits_;
        } else if (auto job = pending_.find(key); job != pending_.end()) {
            // Staged on the worker: at most the rest of its work is waited for, then only the upload.
            kept.emplace(key, upload(job->second.get()));
            pending_.erase(job);
            ++aheadHits_;
        } else {
            kept.emplace(key, upload(stage(layer)));
            ++misses_;
        }
    }
    for (const LayerSetup& layer : frame.layers) {
        VolumeTexture& tex = kept.at(textureKey(layer));
        // A texture staged for another mode (or weight) may lack what this layer needs.
        if (layer.needsGradient && (!tex.gradient || tex.gradientStep != layer.gradientStep)) {
            tex.gradient = uploadGradient(*layer.volume, computeGradient(*layer.volume, layer.gradientStep));
            tex.gradientStep = layer.gradientStep;
        }
        const bool skips = traits(layer.mode).skipping != EmptySpaceSkipping::None;
        if (skips && !tex.blocks) {
            tex.blockValues = keyBlockRanges(*layer.volume, textureKey(layer));
            tex.blocks = uploadBlocks(*layer.volume, tex.blockValues);
        }
    }
    textures_ = std::move(kept);
}

void VolumeTextureCache::prefetch(const FrameSetup& next) {
    std::set<VolumeTextureKey> wanted;
    for (const LayerSetup& layer : next.layers) {
        const VolumeTextureKey key = textureKey(layer);
        wanted.insert(key);
        if (textures_.count(key) || ahead_.count(key) || pending_.count(key)) continue;
        // Copies: the worker must not see the frame change under it.
        pending_.emplace(key, std::async(std::launch::async, [layer] { return stage(layer); }));
    }
    // Double-buffered: what the current frame shows plus the next frame's; older guesses go.
    for (auto it = ahead_.begin(); it != ahead_.end();) it = wanted.count(it->first) ? std::next(it) : ahead_.erase(it);
    for (auto it = pending_.begin(); it != pending_.end();) {
        if (!wanted.count(it->first)) {
            it->second.wait();
            it = pending_.erase(it);
        } else if (it->second.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
            // Staged: upload it now, between frames, so the frame that needs it does not wait.
            ahead_.emplace(it->first, upload(it->second.get()));
            it = pending_.erase(it);
        } else {
            ++it;
        }
    }
}

}  // namespace bauvox::render
