#include "VolumeTextureCache.hpp"

#include <algorithm>
#include <array>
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

/// The block value ranges of a time step (blockRanges) into @p out, and as an RG32F texture
/// (texelFetch only).
void uploadBlockRanges(const Volume& volume, std::size_t step, VolumeTexture& out) {
    const Dims3& d = volume.dims();
    std::array<int, 3> blocks{};
    for (int a = 0; a < 3; ++a) {
        blocks[static_cast<std::size_t>(a)] = std::max<int>(1, static_cast<int>((d[static_cast<std::size_t>(a)] - 1 + shader::kSkipBlock - 1) / shader::kSkipBlock));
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
        case ScalarType::Int8:
        case ScalarType::Int16:
        case ScalarType::UInt32:
        case ScalarType::Int32:
        case ScalarType::Float64: {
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

}  // namespace

void VolumeTextureCache::sync(const FrameSetup& frame) {
    // Keep the textures of the volumes this frame shows; upload the missing ones; drop the rest.
    std::map<std::pair<const Volume*, std::size_t>, VolumeTexture> kept;
    for (const LayerSetup& layer : frame.layers) {
        const auto key = std::make_pair(layer.volume.get(), layer.timeStep);
        if (kept.count(key)) continue;
        if (auto it = textures_.find(key); it != textures_.end()) {
            kept.emplace(key, std::move(it->second));
        } else {
            kept.emplace(key, uploadVolume(layer.volume, layer.timeStep));
        }
    }
    for (const LayerSetup& layer : frame.layers) {
        VolumeTexture& tex = kept.at({layer.volume.get(), layer.timeStep});
        if (layer.needsGradient && !tex.gradient) tex.gradient = uploadGradient(*layer.volume, layer.timeStep);
        const bool skips = traits(layer.mode).skipping != EmptySpaceSkipping::None;
        if (skips && !tex.blocks) uploadBlockRanges(*layer.volume, layer.timeStep, tex);
    }
    textures_ = std::move(kept);
}

}  // namespace bauvox::render
