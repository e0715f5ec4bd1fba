#include "VolumeTextureCache.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <set>
#include <limits>
#include <string>

#include <glm/gtc/packing.hpp>

#include "ShaderInterface.hpp"
#include "bauvox/core/Error.hpp"
#include "bauvox/core/MessageText.hpp"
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

/// The bricked gradient of @p layer's gradientStep: from the bricks of a layer kept only as bricks
/// (never densified), else bricked from its dense volume's gradient.
BrickedGradient layerBrickedGradient(const LayerSetup& layer) {
    if (!layer.volume) return computeBrickedGradient(*layer.bricks);
    return brickGradient(*layer.volume, computeGradient(*layer.volume, layer.gradientStep));
}

/// The CPU work for @p layer's texture: converted texels (@p bricked: the bricks of its step or
/// steps), and the gradient and block ranges when its mode needs them. Thread-safe (reads the volume
/// only; its range cache locks).
StagedTexture stage(const LayerSetup& layer, bool bricked) {
    StagedTexture out;
    out.volume = layer.volume;
    out.key = textureKey(layer);
    if (layer.bricks) {  // kept only as bricks: only the gradient to make
        out.bricks = layer.bricks;
        if (layer.needsGradient) {
            out.brickedGradient = layerBrickedGradient(layer);
            out.gradientStep = layer.gradientStep;
        }
        return out;
    }
    const Volume& v = *layer.volume;
    const int channels = out.key.blendStep != out.key.step ? 2 : 1;
    if (bricked) {
        out.bricks = std::make_shared<const BrickedVolume>(BrickedVolume::fromVolume(v, out.key.step));
        if (channels == 2) out.blendBricks = std::make_shared<const BrickedVolume>(BrickedVolume::fromVolume(v, out.key.blendStep));
        if (layer.needsGradient) {
            out.brickedGradient = layerBrickedGradient(layer);
            out.gradientStep = layer.gradientStep;
        }
        return out;  // the bricks' own ranges serve skipping
    }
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

/// The next coarser level of block ranges @p fine (a grid of @p grid, updated to the coarser grid):
/// GL's mip sizes, max(1, n / 2) per axis, each texel the union of its 2^3 finer texels; the last one
/// along an axis also takes the finer texel an odd size leaves over, so every fine block is covered.
std::vector<glm::vec2> coarserRanges(const std::vector<glm::vec2>& fine, std::array<int, 3>& grid) {
    std::array<int, 3> coarse{};
    for (std::size_t a = 0; a < 3; ++a) coarse[a] = std::max(1, grid[a] / 2);
    std::vector<glm::vec2> out(static_cast<std::size_t>(coarse[0]) * static_cast<std::size_t>(coarse[1]) *
                                   static_cast<std::size_t>(coarse[2]),
                               glm::vec2(std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity()));
    const auto coarseOf = [](int b, int n) { return std::min(b / 2, n - 1); };
    for (int z = 0; z < grid[2]; ++z) {
        for (int y = 0; y < grid[1]; ++y) {
            for (int x = 0; x < grid[0]; ++x) {
                const glm::vec2 r = fine[(static_cast<std::size_t>(z) * static_cast<std::size_t>(grid[1]) + static_cast<std::size_t>(y)) *
                                             static_cast<std::size_t>(grid[0]) + static_cast<std::size_t>(x)];
                glm::vec2& c = out[(static_cast<std::size_t>(coarseOf(z, coarse[2])) * static_cast<std::size_t>(coarse[1]) +
                                    static_cast<std::size_t>(coarseOf(y, coarse[1]))) * static_cast<std::size_t>(coarse[0]) +
                                   static_cast<std::size_t>(coarseOf(x, coarse[0]))];
                c = glm::vec2(std::min(c.x, r.x), std::max(c.y, r.y));
            }
        }
    }
    grid = coarse;
    return out;
}

/// The block value ranges as an RG32F texture (texelFetch only) with the coarser levels down to
/// shader::kSkipCoarseLevel (coarserRanges) where the grid is large enough for GL to have them;
/// @p levels: how many it has.
gl::Texture uploadBlocks(const Volume& volume, const std::vector<glm::vec2>& ranges, int& levels, std::uint64_t& bytes) {
    std::array<int, 3> grid = blockGrid(volume);
    const int largest = std::max({grid[0], grid[1], grid[2]});
    levels = 1;
    while (levels <= shader::kSkipCoarseLevel && (largest >> levels) >= 1) ++levels;
    gl::Texture tex = gl::createTexture(GL_TEXTURE_3D);
    glTextureStorage3D(tex.id(), levels, GL_RG32F, grid[0], grid[1], grid[2]);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTextureSubImage3D(tex.id(), 0, 0, 0, 0, grid[0], grid[1], grid[2], GL_RG, GL_FLOAT, ranges.data());
    bytes = ranges.size() * sizeof(glm::vec2);
    std::vector<glm::vec2> level = ranges;
    for (int l = 1; l < levels; ++l) {
        level = coarserRanges(level, grid);
        glTextureSubImage3D(tex.id(), l, 0, 0, 0, grid[0], grid[1], grid[2], GL_RG, GL_FLOAT, level.data());
        bytes += level.size() * sizeof(glm::vec2);
    }
    glTextureParameteri(tex.id(), GL_TEXTURE_BASE_LEVEL, 0);
    glTextureParameteri(tex.id(), GL_TEXTURE_MAX_LEVEL, levels - 1);
    glTextureParameteri(tex.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(tex.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl::checkGlError("uploading block value ranges");
    return tex;
}

/// Mip levels a dense texture keeps below its base with mipmaps on: factors 2, 4 and 8, the viewer's
/// coarsest interactive frames (RenderView::reductionFactor).
constexpr GLsizei kCoarserLevels = 3;

/// Texture levels of a dense texture of @p d: 1, or with mip levels the base and up to
/// kCoarserLevels halvings (each side at least 1), what coarsenForInteraction's factors up to 8 sample.
GLsizei textureLevels(const Dims3& d, bool mipmaps) {
    if (!mipmaps) return 1;
    const std::uint64_t longest = std::max({d[0], d[1], d[2]});
    GLsizei levels = 1;
    while (levels <= kCoarserLevels && (longest >> levels) >= 1) ++levels;
    return levels;
}

/// GPU bytes of the levels of a texture of @p d with @p texelBytes per texel.
std::uint64_t levelBytes(const Dims3& d, GLsizei levels, std::uint64_t texelBytes) {
    std::uint64_t bytes = 0;
    for (GLsizei l = 0; l < levels; ++l) {
        bytes += std::max<std::uint64_t>(1, d[0] >> l) * std::max<std::uint64_t>(1, d[1] >> l) * std::max<std::uint64_t>(1, d[2] >> l) * texelBytes;
    }
    return bytes;
}

/// Filters a dense texture uploaded at level 0: the coarser levels, when it has them, from GL's
/// box filter, and trilinear within the level a sample names (textureLod; the nearest level, as
/// the detail levels are whole numbers: no second level fetched).
void setDenseFiltering(GLuint tex, GLsizei levels) {
    if (levels > 1) glGenerateTextureMipmap(tex);
    glTextureParameteri(tex, GL_TEXTURE_MIN_FILTER, levels > 1 ? GL_LINEAR_MIPMAP_NEAREST : GL_LINEAR);
}

/// A gradient (computeGradient) as a half-float RGBA texture, with coarser levels when @p mipmaps.
gl::Texture uploadGradient(const Volume& volume, const std::vector<glm::vec3>& gradient, bool mipmaps) {
    const Dims3& d = volume.dims();
    const auto nx = static_cast<GLsizei>(d[0]), ny = static_cast<GLsizei>(d[1]), nz = static_cast<GLsizei>(d[2]);
    gl::Texture tex = gl::createTexture(GL_TEXTURE_3D);
    const GLsizei levels = textureLevels(d, mipmaps);
    glTextureStorage3D(tex.id(), levels, GL_RGBA16F, nx, ny, nz);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTextureSubImage3D(tex.id(), 0, 0, 0, 0, nx, ny, nz, GL_RGB, GL_FLOAT, gradient.data());
    setDenseFiltering(tex.id(), levels);
    glTextureParameteri(tex.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    for (GLenum wrap : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R}) glTextureParameteri(tex.id(), wrap, GL_CLAMP_TO_EDGE);
    gl::checkGlError("uploading a gradient texture");
    return tex;
}

static_assert(shader::kBrickCells == static_cast<int>(kBrickSize) && shader::kBrickBorderCells == static_cast<int>(kBrickBorder),
              "the shaders' bricks are core's BrickedVolume bricks");

/// Most slots along one side of a brick pool (so a slot's cell packs into a float: packedSlot).
constexpr std::size_t kMaxSlotsPerAxis = 256;

/// Slots of a brick pool: along x, y and z of its 3D texture, x fastest.
struct PoolSlots {
    std::size_t x = 1, y = 1, z = 1;
};

/// The slot grid for @p count bricks (at least one slot) in a 3D texture of at most @p maxSize per
/// side, with few slots to spare: r = ceil(n / perAxis) rows of ceil(n / r) slots (one row holds
/// up to perAxis bricks exactly), in z = ceil(r / perAxis) layers of ceil(r / z) rows. Spare
/// slots: fewer than one per row plus one layer's last rows. @throws Error when even maxSize^3 cannot hold them.
PoolSlots poolSlots(std::size_t count, int maxSize, const std::string& what) {
    const std::size_t perAxis = std::min<std::size_t>(static_cast<std::size_t>(maxSize) / kStoredBrickSize, kMaxSlotsPerAxis);
    const std::size_t n = std::max<std::size_t>(count, 1);
    if (perAxis == 0 || n > perAxis * perAxis * perAxis) {  // (perAxis <= 2^16 / 34: no overflow)
        throw Error(what + ": its " + std::to_string(count) + " stored bricks do not fit one brick pool of " + std::to_string(perAxis) +
                    "^3 slots (the GPU's 3D texture size is " + std::to_string(maxSize) + ")");
    }
    const std::size_t rows = (n + perAxis - 1) / perAxis;
    PoolSlots s;
    s.x = (n + rows - 1) / rows;
    s.z = (rows + perAxis - 1) / perAxis;  // rows <= perAxis^2, so z <= perAxis
    s.y = (rows + s.z - 1) / s.z;
    return s;
}

/// The page table's name of slot @p slot of a pool of @p s slots: its cell (cx, cy, cz) packed as
/// cx + 256 cy + 65536 cz, exact in a float, which the shader unpacks with power-of-two scales
/// (slotCell in layers.glsl) instead of integer division per sample.
float packedSlot(std::size_t slot, const PoolSlots& s) {
    return static_cast<float>(slot % s.x + kMaxSlotsPerAxis * (slot / s.x % s.y) + kMaxSlotsPerAxis * kMaxSlotsPerAxis * (slot / (s.x * s.y)));
}

/// 1 / the pool texture's size in texels (the shader's texel -> texture coordinate scale).
glm::vec3 poolScale(const PoolSlots& s) {
    const auto edge = static_cast<float>(kStoredBrickSize);
    return glm::vec3(1.0f) / (glm::vec3(static_cast<float>(s.x), static_cast<float>(s.y), static_cast<float>(s.z)) * edge);
}

/// The texel offset of slot @p slot in a pool of @p s slots.
std::array<GLint, 3> slotOrigin(std::size_t slot, const PoolSlots& s) {
    const auto edge = static_cast<std::size_t>(kStoredBrickSize);
    return {static_cast<GLint>(slot % s.x * edge), static_cast<GLint>(slot / s.x % s.y * edge), static_cast<GLint>(slot / (s.x * s.y) * edge)};
}

/// A 3D texture of @p s slots of kStoredBrickSize^3 texels, filtered linearly (filtering stays
/// inside a slot: the shader samples between the centres of a brick's stored voxels).
gl::Texture createPool(const PoolSlots& s, GLenum internal) {
    const auto edge = static_cast<std::size_t>(kStoredBrickSize);
    gl::Texture tex = gl::createTexture(GL_TEXTURE_3D);
    glTextureStorage3D(tex.id(), 1, internal, static_cast<GLsizei>(s.x * edge), static_cast<GLsizei>(s.y * edge), static_cast<GLsizei>(s.z * edge));
    glTextureParameteri(tex.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTextureParameteri(tex.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    for (GLenum wrap : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R}) glTextureParameteri(tex.id(), wrap, GL_CLAMP_TO_EDGE);
    return tex;
}

/// Bytes of a pool of @p s slots with @p texelBytes per texel.
std::uint64_t poolBytes(const PoolSlots& s, std::uint64_t texelBytes) {
    return static_cast<std::uint64_t>(s.x * s.y * s.z) * kStoredBrickVoxels * texelBytes;
}

/// Index of the first texel of brick (bx, by, bz) in a page table of @p perBrick texels per brick.
std::size_t pageTexel(const Dims3& grid, int perBrick, std::uint64_t bx, std::uint64_t by, std::uint64_t bz) {
    return static_cast<std::size_t>(((bz * grid[1] + by) * grid[0] + bx) * static_cast<std::uint64_t>(perBrick));
}

/// Gives a one-texel page table the full layout (the gradient's entries need texels 1 and 2).
void widenPageTable(VolumeTexture& tex) {
    if (tex.pageTexelsPerBrick == shader::kPageTexelsFull) return;
    std::vector<glm::vec4> wide(tex.pageTable.size() * shader::kPageTexelsFull, glm::vec4(0.0f));
    for (std::size_t b = 0; b < tex.pageTable.size(); ++b) {
        wide[b * shader::kPageTexelsFull] = tex.pageTable[b];
        wide[b * shader::kPageTexelsFull + 1] = glm::vec4(-1.0f, 0.0f, -1.0f, 0.0f);
    }
    tex.pageTable = std::move(wide);
    tex.pageTexelsPerBrick = shader::kPageTexelsFull;
}

/// Uploads the page table @p texels of brick grid @p grid as an RGBA32F texture (texelFetch only).
gl::Texture uploadPageTable(const Dims3& grid, int perBrick, const std::vector<glm::vec4>& texels, int maxSize, const std::string& what) {
    const std::uint64_t width = grid[0] * static_cast<std::uint64_t>(perBrick);
    if (width > static_cast<std::uint64_t>(maxSize) || grid[1] > static_cast<std::uint64_t>(maxSize) || grid[2] > static_cast<std::uint64_t>(maxSize)) {
        throw Error(what + ": its page table of " + std::to_string(grid[0]) + " x " + std::to_string(grid[1]) + " x " + std::to_string(grid[2]) +
                    " bricks exceeds the GPU's 3D texture size of " + std::to_string(maxSize));
    }
    gl::Texture tex = gl::createTexture(GL_TEXTURE_3D);
    glTextureStorage3D(tex.id(), 1, GL_RGBA32F, static_cast<GLsizei>(width), static_cast<GLsizei>(grid[1]), static_cast<GLsizei>(grid[2]));
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTextureSubImage3D(tex.id(), 0, 0, 0, 0, static_cast<GLsizei>(width), static_cast<GLsizei>(grid[1]), static_cast<GLsizei>(grid[2]), GL_RGBA,
                        GL_FLOAT, texels.data());
    glTextureParameteri(tex.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(tex.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl::checkGlError("uploading a page table");
    return tex;
}

/// A volume's name for messages.
std::string volumeName(const std::string& name) { return "volume \"" + escapeForMessage(name) + "\""; }


/// Uploads @p gradient (brickGradient of a dense volume, or computeBrickedGradient of a layer kept
/// only as bricks) as @p tex's gradient pool: every stored gradient brick gets a slot (in brick
/// order); a uniform brick's gradient goes in its page-table texel 2, rounded to half as the pool's
/// texels are. Writes the slots into tex.pageTable (texel 1, z) and uploads the page table again.
void uploadBrickedGradient(VolumeTexture& tex, const BrickedGradient& gradient, const std::string& name, int maxSize) {
    const Dims3& grid = gradient.grid;
    const auto edge = static_cast<GLsizei>(kStoredBrickSize);
    const auto half = [](float v) { return glm::unpackHalf1x16(glm::packHalf1x16(v)); };
    widenPageTable(tex);
    const PoolSlots slots = poolSlots(gradient.bricks.size(), maxSize, name + "'s gradient");
    tex.gradient = createPool(slots, GL_RGBA16F);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    for (std::size_t k = 0; k < gradient.bricks.size(); ++k) {
        const auto o = slotOrigin(k, slots);
        glTextureSubImage3D(tex.gradient.id(), 0, o[0], o[1], o[2], edge, edge, edge, GL_RGB, GL_FLOAT, gradient.bricks[k].data());
    }
    gl::checkGlError("uploading a gradient brick pool");
    std::size_t b = 0;
    for (std::uint64_t bz = 0; bz < grid[2]; ++bz) {
        for (std::uint64_t by = 0; by < grid[1]; ++by) {
            for (std::uint64_t bx = 0; bx < grid[0]; ++bx, ++b) {
                const std::size_t t = pageTexel(grid, tex.pageTexelsPerBrick, bx, by, bz);
                if (gradient.stored[b] < 0) {
                    const glm::vec3& g = gradient.uniform[b];
                    tex.pageTable[t + 1].z = -1.0f;
                    tex.pageTable[t + 2] = glm::vec4(half(g.x), half(g.y), half(g.z), 0.0f);
                } else {
                    tex.pageTable[t + 1].z = packedSlot(static_cast<std::size_t>(gradient.stored[b]), slots);
                }
            }
        }
    }
    tex.blocks = uploadPageTable(grid, tex.pageTexelsPerBrick, tex.pageTable, maxSize, name);
    tex.gpuBytes = tex.valueBytes + tex.pageTable.size() * sizeof(glm::vec4);
    tex.gradientBytes = poolBytes(slots, 8);  // RGBA16F
}

}  // namespace

/// The streaming state of a bricked layer whose bricks exceed its share of the GPU memory budget
/// (docs/design.md, "Streaming under a GPU memory budget"). A brick that needs a slot (its value or,
/// lit, its gradient is stored) is resident in one slot of both pools, or not resident: then its
/// page-table slot is kNotResident and the shader draws its stand-in, which page-table texel 0's
/// value (its mean) and texel 2 (its mean gradient) always hold for such a brick. The range in
/// texel 0 stays the brick's true one, so skipping is what it is unbudgeted.
struct BrickStream {
    std::shared_ptr<const BrickedVolume> bricks;
    /// Lit: the gradient's bricks, uploaded with the value brick into the same slot of the gradient pool.
    std::shared_ptr<const BrickedGradient> gradient;
    PoolSlots slots;
    std::size_t slotCount = 0;
    TexelFormat format{};
    std::string name;
    /// Per slot: the brick it holds (-1: free) and the last frame that sampled it (LRU).
    std::vector<std::int64_t> slotBrick;
    std::vector<std::uint64_t> slotUsed;
    /// Per brick: its slot (-1: not resident), and whether it needs one at all.
    std::vector<std::int64_t> brickSlot;
    std::vector<std::uint8_t> needsSlot;
    std::size_t needing = 0;
    /// Scratch for bricks of types the pool holds as float.
    std::vector<float> converted;
};

namespace {

/// A page-table slot that names no pool cell: the brick is stored but not resident (-1: uniform).
constexpr float kNotResident = -2.0f;

std::string mebibytes(std::uint64_t bytes) {
    char text[48];
    std::snprintf(text, sizeof text, "%.1f MiB", static_cast<double>(bytes) / (1024.0 * 1024.0));
    return text;
}

/// What a bricked layer needs on the GPU with every brick resident: its stored bricks (of both steps),
/// its gradient's, and its page table (spare pool slots aside).
std::uint64_t brickedBytes(const StagedTexture& staged) {
    const BrickedVolume& a = *staged.bricks;
    const Dims3& grid = a.brickGrid();
    const bool full = staged.blendBricks || staged.brickedGradient;
    const std::uint64_t pages = grid[0] * grid[1] * grid[2] * static_cast<std::uint64_t>(full ? shader::kPageTexelsFull : shader::kPageTexelsOneStep) *
                                sizeof(glm::vec4);
    const std::uint64_t values = (a.storedBrickCount() + (staged.blendBricks ? staged.blendBricks->storedBrickCount() : 0)) *
                                 static_cast<std::uint64_t>(kStoredBrickVoxels) * texelFormat(a.scalarType(), 1).bytesPerChannel;
    const std::uint64_t gradients = staged.brickedGradient ? staged.brickedGradient->bricks.size() * static_cast<std::uint64_t>(kStoredBrickVoxels) * 8 : 0;
    return pages + values + gradients;
}

/// The mean of stored brick @p k's finite voxels in texel units (NaN when it has none): its stand-in.
float meanTexel(const BrickedVolume& bricks, std::uint32_t k, float valueScale) {
    double sum = 0.0;
    std::size_t n = 0;
    visitScalarType(bricks.scalarType(), [&]<class T>(T) {
        const T* in = reinterpret_cast<const T*>(bricks.storedBrick(k).data());
        for (std::size_t v = 0; v < kStoredBrickVoxels; ++v) {
            const auto x = static_cast<double>(in[v]);
            if (std::isfinite(x)) {
                sum += x;
                ++n;
            }
        }
    });
    return n > 0 ? static_cast<float>(sum / static_cast<double>(n) / static_cast<double>(valueScale)) : std::numeric_limits<float>::quiet_NaN();
}

/// The mean of a stored gradient brick, rounded to half as the pool's texels are: its stand-in.
glm::vec3 meanGradient(const std::vector<glm::vec3>& brick) {
    glm::dvec3 sum(0.0);
    std::size_t n = 0;
    for (const glm::vec3& g : brick) {
        if (std::isfinite(g.x) && std::isfinite(g.y) && std::isfinite(g.z)) {
            sum += glm::dvec3(g);
            ++n;
        }
    }
    const glm::vec3 mean = n > 0 ? glm::vec3(sum / static_cast<double>(n)) : glm::vec3(0.0f);
    const auto half = [](float v) { return glm::unpackHalf1x16(glm::packHalf1x16(v)); };
    return {half(mean.x), half(mean.y), half(mean.z)};
}

/// Uploads brick @p brick's page-table texels (after its slot changed).
void writePageTexels(const VolumeTexture& tex, std::size_t brick) {
    const Dims3& grid = tex.stream->bricks->brickGrid();
    const auto x = static_cast<GLint>(brick % grid[0]), y = static_cast<GLint>(brick / grid[0] % grid[1]),
               z = static_cast<GLint>(brick / (grid[0] * grid[1]));
    const int per = tex.pageTexelsPerBrick;
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTextureSubImage3D(tex.blocks.id(), 0, x * per, y, z, per, 1, 1, GL_RGBA, GL_FLOAT, &tex.pageTable[brick * static_cast<std::size_t>(per)]);
}

/// Marks the brick in @p slot not resident (its stand-in is drawn) and frees the slot.
void evictSlot(VolumeTexture& tex, std::size_t slot) {
    BrickStream& s = *tex.stream;
    const std::int64_t brick = s.slotBrick[slot];
    if (brick < 0) return;
    const auto t = static_cast<std::size_t>(brick) * static_cast<std::size_t>(tex.pageTexelsPerBrick);
    if (BrickedVolume::isStored(s.bricks->pageTable()[static_cast<std::size_t>(brick)])) tex.pageTable[t].x = kNotResident;
    if (s.gradient && s.gradient->stored[static_cast<std::size_t>(brick)] >= 0) tex.pageTable[t + 1].z = kNotResident;
    s.brickSlot[static_cast<std::size_t>(brick)] = -1;
    s.slotBrick[slot] = -1;
}

/// Copies brick @p brick's value (and gradient) brick into free slot @p slot and names the slot in its
/// page-table texels (tex.pageTable; writePageTexels uploads them).
void loadBrick(VolumeTexture& tex, std::size_t brick, std::size_t slot) {
    BrickStream& s = *tex.stream;
    const auto edge = static_cast<GLsizei>(kStoredBrickSize);
    const auto o = slotOrigin(slot, s.slots);
    const std::size_t t = brick * static_cast<std::size_t>(tex.pageTexelsPerBrick);
    const std::uint32_t e = s.bricks->pageTable()[brick];
    if (BrickedVolume::isStored(e)) {
        const std::span<const std::byte> bytes = s.bricks->storedBrick(e);
        const void* texels = bytes.data();
        if (!uploadsAsStored(s.bricks->scalarType(), 1)) {
            s.converted.resize(kStoredBrickVoxels);
            visitScalarType(s.bricks->scalarType(), [&]<class T>(T) {
                const T* in = reinterpret_cast<const T*>(bytes.data());
                for (std::size_t v = 0; v < s.converted.size(); ++v) s.converted[v] = static_cast<float>(in[v]);
            });
            texels = s.converted.data();
        }
        glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
        glTextureSubImage3D(tex.texture.id(), 0, o[0], o[1], o[2], edge, edge, edge, s.format.format, s.format.type, texels);
        tex.pageTable[t].x = packedSlot(slot, s.slots);
    }
    if (s.gradient && s.gradient->stored[brick] >= 0) {
        glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
        glTextureSubImage3D(tex.gradient.id(), 0, o[0], o[1], o[2], edge, edge, edge, GL_RGB, GL_FLOAT,
                            s.gradient->bricks[static_cast<std::size_t>(s.gradient->stored[brick])].data());
        tex.pageTable[t + 1].z = packedSlot(slot, s.slots);
    }
    s.slotBrick[slot] = static_cast<std::int64_t>(brick);
    s.brickSlot[brick] = static_cast<std::int64_t>(slot);
}

/// A bricked layer (one step) whose bricks exceed @p budget: pools of as many slots as fit beside the
/// page table, filled with the first bricks in brick order; every other brick stands in by its mean
/// (and mean gradient) until a frame wants it (VolumeTextureCache::collectFeedback).
/// @throws Error when the budget cannot hold one brick beside the page table.
VolumeTexture uploadStreamed(StagedTexture staged, int maxSize, std::uint64_t budget) {
    const BrickedVolume& a = *staged.bricks;
    const std::string name = volumeName(staged.volume ? staged.volume->name() : a.name());
    auto s = std::make_shared<BrickStream>();
    s->bricks = staged.bricks;
    if (staged.brickedGradient) s->gradient = std::make_shared<const BrickedGradient>(std::move(*staged.brickedGradient));
    s->format = texelFormat(a.scalarType(), 1);
    s->name = name;
    const Dims3& grid = a.brickGrid();
    const auto bricks = static_cast<std::size_t>(grid[0] * grid[1] * grid[2]);
    VolumeTexture out;
    out.keepAlive = staged.volume;
    out.keepBricks = staged.bricks;
    out.bricked = true;
    out.valueScale = s->format.valueScale;
    out.pageTexelsPerBrick = s->gradient ? shader::kPageTexelsFull : shader::kPageTexelsOneStep;
    const std::uint64_t pageBytes = static_cast<std::uint64_t>(bricks) * static_cast<std::uint64_t>(out.pageTexelsPerBrick) * sizeof(glm::vec4);
    const std::uint64_t slotBytes = static_cast<std::uint64_t>(kStoredBrickVoxels) * (s->format.bytesPerChannel + (s->gradient ? 8u : 0u));
    if (budget < pageBytes + slotBytes) {
        throw Error(name + ": the GPU memory budget of " + mebibytes(budget) + " cannot hold one brick (" + mebibytes(slotBytes) +
                    (s->gradient ? " with its gradient" : "") + ") beside the page table (" + mebibytes(pageBytes) + ")");
    }
    s->needsSlot.assign(bricks, 0);
    for (std::size_t b = 0; b < bricks; ++b) {
        const bool value = BrickedVolume::isStored(a.pageTable()[b]);
        const bool gradient = s->gradient && s->gradient->stored[b] >= 0;
        s->needsSlot[b] = value || gradient ? 1 : 0;
        s->needing += s->needsSlot[b];
    }
    // As many slots as the budget holds, counting the pool's spare cells (poolSlots rounds up).
    const std::size_t perAxis = std::min<std::size_t>(static_cast<std::size_t>(maxSize) / kStoredBrickSize, kMaxSlotsPerAxis);
    std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>((budget - pageBytes) / slotBytes, s->needing));
    n = std::max<std::size_t>(1, std::min(n, perAxis * perAxis * perAxis));
    PoolSlots slots = poolSlots(n, maxSize, name);
    while (n > 1 && static_cast<std::uint64_t>(slots.x * slots.y * slots.z) * slotBytes > budget - pageBytes) slots = poolSlots(--n, maxSize, name);
    s->slots = slots;
    s->slotCount = std::min(slots.x * slots.y * slots.z, std::max<std::size_t>(s->needing, 1));
    s->slotBrick.assign(s->slotCount, -1);
    s->slotUsed.assign(s->slotCount, 0);
    s->brickSlot.assign(bricks, -1);
    out.texture = createPool(slots, s->format.internal);
    out.poolScale = poolScale(slots);
    if (s->gradient) out.gradient = createPool(slots, GL_RGBA16F);
    out.gradientStep = staged.gradientStep;
    // Page table: stored bricks not resident (their stand-ins), uniform ones as unbudgeted.
    out.pageTable.assign(bricks * static_cast<std::size_t>(out.pageTexelsPerBrick), glm::vec4(0.0f));
    out.blockValues.resize(bricks);
    const float inf = std::numeric_limits<float>::infinity();
    for (std::size_t b = 0; b < bricks; ++b) {
        const std::uint32_t e = a.pageTable()[b];
        const glm::vec2 first = BrickedVolume::isStored(e)
                                    ? glm::vec2(kNotResident, meanTexel(a, e, s->format.valueScale))
                                    : glm::vec2(-1.0f, static_cast<float>(a.uniformValue(e & ~BrickedVolume::kUniformBrick) /
                                                                          static_cast<double>(s->format.valueScale)));
        const ValueRange r = a.brickRange(b % grid[0], b / grid[0] % grid[1], b / (grid[0] * grid[1]));
        const glm::vec2 range = r.valid() ? glm::vec2(static_cast<float>(r.min), static_cast<float>(r.max)) : glm::vec2(inf, -inf);
        const std::size_t t = b * static_cast<std::size_t>(out.pageTexelsPerBrick);
        out.pageTable[t] = glm::vec4(first, range);
        out.blockValues[b] = range;
        if (s->gradient) {
            const std::int32_t g = s->gradient->stored[b];
            const auto half = [](float v) { return glm::unpackHalf1x16(glm::packHalf1x16(v)); };
            const glm::vec3& u = s->gradient->uniform[b];
            out.pageTable[t + 1] = glm::vec4(-1.0f, 0.0f, g >= 0 ? kNotResident : -1.0f, 0.0f);
            out.pageTable[t + 2] = g >= 0 ? glm::vec4(meanGradient(s->gradient->bricks[static_cast<std::size_t>(g)]), 0.0f)
                                          : glm::vec4(half(u.x), half(u.y), half(u.z), 0.0f);
        }
    }
    out.stream = s;
    for (std::size_t b = 0, slot = 0; b < bricks && slot < s->slotCount; ++b) {
        if (s->needsSlot[b]) loadBrick(out, b, slot++);
    }
    gl::checkGlError("uploading a streamed brick pool");
    out.blocks = uploadPageTable(grid, out.pageTexelsPerBrick, out.pageTable, maxSize, name);
    out.valueBytes = poolBytes(slots, s->format.bytesPerChannel);
    out.gpuBytes = out.valueBytes + pageBytes;
    out.gradientBytes = s->gradient ? poolBytes(slots, 8) : 0;
    out.gridX = static_cast<int>(grid[0]);
    out.gridXY = static_cast<int>(grid[0] * grid[1]);
    return out;
}

/// The GL half of a bricked layer: every stored brick of @p staged's step (and blended step) copied
/// into one pool as it is (8- and 16-bit integers and float32 keep their bytes; other types become
/// float, as the dense texture's do), the page table (per brick: slot or uniform value of each
/// step, its range, its gradient's slot), and the bricked gradient when staged.
VolumeTexture uploadBricked(StagedTexture staged, int maxSize, std::uint64_t budget) {
    const BrickedVolume& a = *staged.bricks;
    const BrickedVolume* b = staged.blendBricks.get();
    const std::string name = volumeName(staged.volume ? staged.volume->name() : a.name());
    const TexelFormat f = texelFormat(a.scalarType(), 1);
    if (budget > 0 && brickedBytes(staged) > budget) {
        if (b) {
            throw Error(name + ": two blended time steps of bricks (" + mebibytes(brickedBytes(staged)) + ") exceed the GPU memory budget of " +
                        mebibytes(budget) + ", and blended steps are not streamed");
        }
        return uploadStreamed(std::move(staged), maxSize, budget);
    }
    VolumeTexture out;
    out.keepAlive = staged.volume;
    out.keepBricks = staged.bricks;
    out.bricked = true;
    out.valueScale = f.valueScale;
    const std::size_t count = a.storedBrickCount() + (b ? b->storedBrickCount() : 0);
    const PoolSlots slots = poolSlots(count, maxSize, name);
    out.texture = createPool(slots, f.internal);
    out.poolScale = poolScale(slots);
    const bool asStored = uploadsAsStored(a.scalarType(), 1);
    std::vector<float> converted(asStored ? 0 : kStoredBrickVoxels);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    const auto edge = static_cast<GLsizei>(kStoredBrickSize);
    const auto copyBricks = [&](const BrickedVolume& bricks, std::size_t firstSlot) {
        for (std::uint32_t k = 0; k < bricks.storedBrickCount(); ++k) {
            const std::span<const std::byte> bytes = bricks.storedBrick(k);
            const void* texels = bytes.data();
            if (!asStored) {
                visitScalarType(bricks.scalarType(), [&]<class T>(T) {
                    const T* in = reinterpret_cast<const T*>(bytes.data());
                    for (std::size_t v = 0; v < converted.size(); ++v) converted[v] = static_cast<float>(in[v]);
                });
                texels = converted.data();
            }
            const auto o = slotOrigin(firstSlot + k, slots);
            glTextureSubImage3D(out.texture.id(), 0, o[0], o[1], o[2], edge, edge, edge, f.format, f.type, texels);
        }
    };
    copyBricks(a, 0);
    if (b) copyBricks(*b, a.storedBrickCount());
    gl::checkGlError("uploading a brick pool");
    // Page table (pageEntry in layers.glsl): texel 0: the step's slot (or -1) and uniform value, the
    // brick's range; texel 1 (two steps or lit): the blended step's entry, the gradient's slot;
    // texel 2: the uniform gradient. One unlit step needs texel 0 only.
    const Dims3& grid = a.brickGrid();
    out.pageTexelsPerBrick = b || staged.brickedGradient ? shader::kPageTexelsFull : shader::kPageTexelsOneStep;
    out.pageTable.assign(static_cast<std::size_t>(grid[0] * grid[1] * grid[2]) * static_cast<std::size_t>(out.pageTexelsPerBrick), glm::vec4(0.0f));
    out.blockValues.resize(static_cast<std::size_t>(grid[0] * grid[1] * grid[2]));
    const auto entry = [&](const BrickedVolume& bricks, std::uint32_t e, std::size_t firstSlot) {
        if (BrickedVolume::isStored(e)) return glm::vec2(packedSlot(firstSlot + e, slots), 0.0f);
        return glm::vec2(-1.0f, static_cast<float>(bricks.uniformValue(e & ~BrickedVolume::kUniformBrick) / static_cast<double>(f.valueScale)));
    };
    const float inf = std::numeric_limits<float>::infinity();
    for (std::uint64_t bz = 0; bz < grid[2]; ++bz) {
        for (std::uint64_t by = 0; by < grid[1]; ++by) {
            for (std::uint64_t bx = 0; bx < grid[0]; ++bx) {
                const std::uint64_t index = a.brickIndex(bx, by, bz);
                const glm::vec2 first = entry(a, a.pageTable()[index], 0);
                const glm::vec2 second = b ? entry(*b, b->pageTable()[index], a.storedBrickCount()) : glm::vec2(-1.0f, 0.0f);
                // The range any sample in the brick can take (of both steps: a blend lies between them);
                // a brick of only NaN has the empty range, as blockRanges gives.
                glm::vec2 range(inf, -inf);
                for (const BrickedVolume* v : {&a, b}) {
                    if (!v) continue;
                    const ValueRange r = v->brickRange(bx, by, bz);
                    if (r.valid()) range = glm::vec2(std::min(range.x, static_cast<float>(r.min)), std::max(range.y, static_cast<float>(r.max)));
                }
                const std::size_t t = pageTexel(grid, out.pageTexelsPerBrick, bx, by, bz);
                out.pageTable[t] = glm::vec4(first, range);
                if (out.pageTexelsPerBrick == shader::kPageTexelsFull) out.pageTable[t + 1] = glm::vec4(second, -1.0f, 0.0f);
                out.blockValues[static_cast<std::size_t>(index)] = range;
            }
        }
    }
    out.blocks = uploadPageTable(grid, out.pageTexelsPerBrick, out.pageTable, maxSize, name);
    out.valueBytes = poolBytes(slots, f.bytesPerChannel);
    out.gpuBytes = out.valueBytes + out.pageTable.size() * sizeof(glm::vec4);
    if (staged.brickedGradient) {
        uploadBrickedGradient(out, *staged.brickedGradient, name, maxSize);
        out.gradientStep = staged.gradientStep;
    }
    return out;
}

/// The GL half: the texture of @p staged's step (one channel) or steps (red and green), with its
/// gradient and block ranges when staged; bricked when staged so, streamed when its bricks exceed
/// @p budget (0: none); a dense one with coarser mip levels when @p mipmaps. @throws Error when a
/// dense volume exceeds the GPU's 3D texture size @p maxSize (the cache bricks those) or a brick
/// pool does not fit.
VolumeTexture upload(StagedTexture staged, int maxSize, std::uint64_t budget, bool mipmaps) {
    if (staged.bricks) return uploadBricked(std::move(staged), maxSize, budget);
    const Volume& volume = *staged.volume;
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
    const GLsizei levels = textureLevels(d, mipmaps);
    glTextureStorage3D(tex, levels, f.internal, nx, ny, nz);
    const void* texels = staged.texels.empty() ? static_cast<const void*>(volume.bytes(staged.key.step).data())
                                               : static_cast<const void*>(staged.texels.data());
    glTextureSubImage3D(tex, 0, 0, 0, 0, nx, ny, nz, f.format, f.type, texels);
    setDenseFiltering(tex, levels);
    glTextureParameteri(tex, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    for (GLenum wrap : {GL_TEXTURE_WRAP_S, GL_TEXTURE_WRAP_T, GL_TEXTURE_WRAP_R}) {
        glTextureParameteri(tex, wrap, GL_CLAMP_TO_EDGE);
    }
    gl::checkGlError("uploading a volume texture");
    out.gpuBytes = levelBytes(d, levels, static_cast<std::uint64_t>(channels) * f.bytesPerChannel);
    if (staged.gradient) {
        out.gradient = uploadGradient(volume, *staged.gradient, mipmaps);
        out.gradientStep = staged.gradientStep;
        out.gradientBytes = levelBytes(d, levels, 8);  // RGBA16F
    }
    if (staged.blocks) {
        std::uint64_t bytes = 0;
        out.blocks = uploadBlocks(volume, *staged.blocks, out.skipLevels, bytes);
        out.blockValues = std::move(*staged.blocks);
        out.gpuBytes += bytes;
    }
    return out;
}

}  // namespace

VolumeTextureKey textureKey(const LayerSetup& layer) noexcept {
    return {layer.volume.get(), layer.bricks.get(), layer.timeStep, layer.blended() ? layer.blendStep : layer.timeStep};
}

VolumeTextureCache::VolumeTextureCache() = default;

int VolumeTextureCache::maxTextureSize() {
    if (max3dTextureSize_ == 0) glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &max3dTextureSize_);
    return max3dTextureSize_;
}

bool VolumeTextureCache::bricks(const LayerSetup& layer) {
    if (layer.bricks) return true;
    const Volume& volume = *layer.volume;
    switch (bricking_) {
        case Bricking::Always: return true;
        case Bricking::WhereNeeded: break;
    }
    const Dims3& d = volume.dims();
    const auto limit = static_cast<std::uint64_t>(maxTextureSize());
    return d[0] > limit || d[1] > limit || d[2] > limit;
}

void VolumeTextureCache::setBricking(Bricking bricking) {
    if (bricking == bricking_) return;
    bricking_ = bricking;
    dropTextures();
}

void VolumeTextureCache::setMipmaps(bool on) {
    if (on == mipmaps_) return;
    mipmaps_ = on;
    dropTextures();
}

void VolumeTextureCache::dropTextures() {
    for (auto& [key, job] : pending_) {
        if (job.valid()) job.wait();
    }
    pending_.clear();
    ahead_.clear();
    textures_.clear();
}

std::uint64_t VolumeTextureCache::residentBytes() const noexcept {
    std::uint64_t bytes = 0;
    for (const auto& [key, tex] : textures_) bytes += tex.gpuBytes + tex.gradientBytes;
    return bytes;
}

VolumeTextureCache::~VolumeTextureCache() {
    // Workers read volumes the futures keep alive; wait for them before the textures go.
    for (auto& [key, job] : pending_) {
        if (job.valid()) job.wait();
    }
}

namespace {

/// Bytes of the brick pools and page tables in @p textures, but the one of @p except.
std::uint64_t bricksHeld(const std::map<VolumeTextureKey, VolumeTexture>& textures, const VolumeTextureKey* except = nullptr) {
    std::uint64_t bytes = 0;
    for (const auto& [key, tex] : textures) {
        if (tex.bricked && (!except || key != *except)) bytes += tex.gpuBytes + tex.gradientBytes;
    }
    return bytes;
}

}  // namespace

std::uint64_t VolumeTextureCache::budgetLeft(const std::map<VolumeTextureKey, VolumeTexture>& kept, const VolumeTextureKey* except) const {
    if (budget_ == 0) return 0;
    const std::uint64_t held = bricksHeld(kept, except);
    // (1 byte, not 0: 0 means no budget; the upload then says it cannot hold a brick.)
    return held < budget_ ? budget_ - held : 1;
}

void VolumeTextureCache::sync(const FrameSetup& frame) {
    // Keep the textures of the volumes this frame shows (already resident, or uploaded ahead);
    // upload the missing ones; drop the rest, so only this frame's steps stay on the GPU. The
    // missing ones come second, so each bricked one gets what the kept ones leave of the budget.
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
        }
    }
    for (const LayerSetup& layer : frame.layers) {
        const VolumeTextureKey key = textureKey(layer);
        if (kept.count(key)) continue;
        if (auto job = pending_.find(key); job != pending_.end()) {
            // Staged on the worker: at most the rest of its work is waited for, then only the upload.
            kept.emplace(key, upload(job->second.get(), maxTextureSize(), budgetLeft(kept), mipmaps_));
            pending_.erase(job);
            ++aheadHits_;
        } else {
            kept.emplace(key, upload(stage(layer, bricks(layer)), maxTextureSize(), budgetLeft(kept), mipmaps_));
            ++misses_;
        }
    }
    for (const LayerSetup& layer : frame.layers) {
        const VolumeTextureKey key = textureKey(layer);
        VolumeTexture& tex = kept.at(key);
        // A texture staged for another mode (or weight) may lack what this layer needs.
        if (layer.needsGradient && (!tex.gradient || tex.gradientStep != layer.gradientStep)) {
            if (tex.stream) {  // its slots hold both pools' bricks: made anew with the gradient
                tex = upload(stage(layer, true), maxTextureSize(), budgetLeft(kept, &key), mipmaps_);
            } else if (tex.bricked) {
                uploadBrickedGradient(tex, layerBrickedGradient(layer), volumeName(layer.volume ? layer.volume->name() : layer.bricks->name()),
                                      maxTextureSize());
            } else {
                tex.gradient = uploadGradient(*layer.volume, computeGradient(*layer.volume, layer.gradientStep), mipmaps_);
                const Dims3& d = layer.volume->dims();
                tex.gradientBytes = levelBytes(d, textureLevels(d, mipmaps_), 8);
            }
            tex.gradientStep = layer.gradientStep;
        }
        const bool skips = traits(layer.mode).skipping != EmptySpaceSkipping::None;
        if (skips && !tex.blocks) {  // (a bricked texture always has its page table and ranges)
            tex.blockValues = keyBlockRanges(*layer.volume, textureKey(layer));
            std::uint64_t bytes = 0;
            tex.blocks = uploadBlocks(*layer.volume, tex.blockValues, tex.skipLevels, bytes);
            tex.gpuBytes += bytes;
        }
    }
    textures_ = std::move(kept);
}

void VolumeTextureCache::setGpuMemoryBudget(std::uint64_t bytes) {
    if (bytes == budget_) return;
    budget_ = bytes;
    dropTextures();
}

void VolumeTextureCache::bindFeedback() {
    std::size_t total = 0;
    for (auto& [key, tex] : textures_) {
        if (!tex.stream) continue;
        tex.feedbackOffset = static_cast<int>(total);
        total += 2 * tex.stream->brickSlot.size();
    }
    feedbackUsed_ = total;
    if (total == 0) return;
    if (total > feedbackSize_) {
        feedback_ = gl::createBuffer();
        glNamedBufferStorage(feedback_.id(), static_cast<GLsizeiptr>(total * sizeof(std::uint32_t)), nullptr, GL_DYNAMIC_STORAGE_BIT);
        feedbackSize_ = total;
    }
    const GLuint zero = 0;
    glClearNamedBufferSubData(feedback_.id(), GL_R32UI, 0, static_cast<GLsizeiptr>(total * sizeof(std::uint32_t)), GL_RED_INTEGER, GL_UNSIGNED_INT,
                              &zero);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, shader::kBindingBrickFeedback, feedback_.id());
    gl::checkGlError("clearing the brick feedback");
}

BrickStreaming VolumeTextureCache::collectFeedback() {
    BrickStreaming out;
    if (feedbackUsed_ == 0) return out;
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
    std::vector<std::uint32_t> flags(feedbackUsed_);
    glGetNamedBufferSubData(feedback_.id(), 0, static_cast<GLsizeiptr>(flags.size() * sizeof(std::uint32_t)), flags.data());
    ++frameNumber_;
    for (auto& [key, tex] : textures_) {
        if (!tex.stream) continue;
        BrickStream& s = *tex.stream;
        ++out.layers;
        out.slotCount += s.slotCount;
        out.bricks += s.needing;
        const std::uint32_t* f = flags.data() + tex.feedbackOffset;
        std::vector<std::size_t> wanted;
        std::size_t used = 0;
        for (std::size_t b = 0; b < s.brickSlot.size(); ++b) {
            const std::int64_t slot = s.brickSlot[b];
            if (slot >= 0 && f[2 * b + 1] != 0) {
                s.slotUsed[static_cast<std::size_t>(slot)] = frameNumber_;
                ++used;
            }
            if (slot < 0 && s.needsSlot[b] && f[2 * b] != 0) wanted.push_back(b);
        }
        // Slots for the wanted bricks: free ones, then those this frame did not sample, least recently used first.
        std::vector<std::size_t> slots, idle;
        for (std::size_t k = 0; k < s.slotCount; ++k) {
            if (s.slotBrick[k] < 0) {
                slots.push_back(k);
            } else if (s.slotUsed[k] != frameNumber_) {
                idle.push_back(k);
            }
        }
        std::stable_sort(idle.begin(), idle.end(), [&](std::size_t x, std::size_t y) { return s.slotUsed[x] < s.slotUsed[y]; });
        slots.insert(slots.end(), idle.begin(), idle.end());
        const std::size_t count = std::min(wanted.size(), slots.size());
        for (std::size_t k = 0; k < count; ++k) {
            const std::int64_t old = s.slotBrick[slots[k]];
            if (old >= 0) {
                evictSlot(tex, slots[k]);
                writePageTexels(tex, static_cast<std::size_t>(old));
                ++out.evicted;
            }
            loadBrick(tex, wanted[k], slots[k]);
            writePageTexels(tex, wanted[k]);
        }
        out.wanted += wanted.size();
        out.used += used;
        out.uploaded += count;
        if (count < wanted.size() && out.shortfall.empty()) {
            out.shortfall = "the frame needs at least " + std::to_string(used + wanted.size()) + " bricks of " + s.name +
                            " at once, the GPU memory budget of " + mebibytes(budget_) + " holds " + std::to_string(s.slotCount);
        }
    }
    gl::checkGlError("streaming bricks");
    out.exact = out.wanted == 0;
    return out;
}

void VolumeTextureCache::prefetch(const FrameSetup& next) {
    std::set<VolumeTextureKey> wanted;
    for (const LayerSetup& layer : next.layers) {
        const VolumeTextureKey key = textureKey(layer);
        wanted.insert(key);
        if (textures_.count(key) || ahead_.count(key) || pending_.count(key)) continue;
        // Copies: the worker must not see the frame change under it.
        const bool bricked = bricks(layer);
        pending_.emplace(key, std::async(std::launch::async, [layer, bricked] { return stage(layer, bricked); }));
    }
    // Double-buffered: what the current frame shows plus the next frame's; older guesses go.
    for (auto it = ahead_.begin(); it != ahead_.end();) it = wanted.count(it->first) ? std::next(it) : ahead_.erase(it);
    for (auto it = pending_.begin(); it != pending_.end();) {
        if (!wanted.count(it->first)) {
            it->second.wait();
            it = pending_.erase(it);
        } else if (it->second.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
            // Staged: upload it now, between frames, so the frame that needs it does not wait.
            ahead_.emplace(it->first, upload(it->second.get(), maxTextureSize(), budget_, mipmaps_));
            it = pending_.erase(it);
        } else {
            ++it;
        }
    }
}

}  // namespace bauvox::render
