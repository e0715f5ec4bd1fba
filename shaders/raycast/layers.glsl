// The volume layers: their uniforms, their textures and the ray segment through each one.
// The C++ mirror is GlLayer in render/src/GlRenderer.cpp (std140); the CPU mirror is
// render/src/ReferenceRenderer.cpp.

struct Layer {
    mat4 buildingToIndex;  // building position -> continuous grid index
    mat4 buildingToLocal;  // building position -> the volume's local frame (cuts, subset)
    mat4 normalMatrix;     // mat3: index-space gradient -> building-space gradient
    vec4 dims;             // xyz: grid dimensions, w: cloud reference step (m)
    vec4 valueMap;         // x: texel -> data value, y: TF domain min, z: 1 / (max - min), w: accumulation scale
    ivec4 info;            // x: the RenderMode's number (for debugging), y: flags (LAYER_*), z: clip mask, w: max hits
    ivec4 conditionRange;  // x: first condition, y: condition count
    vec4 subsetMin;        // local frame
    vec4 subsetMax;
    vec4 cutPosition;      // local frame, per axis
    ivec4 cutEnabled;
    vec4 thresholds;       // x: surface threshold, y: opaque surface threshold (data units)
    vec4 surfaceColour;    // rgb, a: opacity
    vec4 surfaceTerms;     // ambient, diffuse, specular, shininess
    vec4 opaqueColour;
    vec4 opaqueTerms;
    vec4 time;             // x: the weight of the second time step (the texture's green channel),
                           // y: a copy at an earlier step (prev, rate): the time back, NaN if there is no such step
    mat4 indexToBuilding;  // continuous grid index -> building position (derived layers' sample points)
    vec4 bricks;           // bricked layers: xyz: 1 / the brick pool's size in texels
    ivec4 pages;           // bricked layers: x: page-table texels per brick (1: one unlit step, 3);
                           // streamed: y: the first of its uints in BrickFeedback, z: brick grid x, w: x * y
    vec4 contourLevels;    // contours (modes/contours.glsl): base, step, width in pixels, difference spacing (m)
    vec4 contourColour;    // rgba
};

layout(std140, binding = BINDING_LAYERS) uniform LayerBlock {
    Layer u_layers[MAX_LAYERS];
};

layout(binding = UNIT_TRANSFER_TABLES) uniform sampler1DArray u_transferFunctions;  // one table per layer (array layer i)
// A bricked layer (layerIsBricked) has its brick pool here, its gradient pool on u_gradients and its
// page table on u_blockRanges (VolumeTextureCache.cpp; docs/design.md, "Bricked volumes").
layout(binding = UNIT_VOLUMES) uniform sampler3D u_volumes[MAX_LAYERS];
layout(binding = UNIT_GRADIENTS) uniform sampler3D u_gradients[MAX_LAYERS];
// Per block of SKIP_BLOCK^3 cells: the smallest and largest data value any sample in it can take
// (blockRanges in VolumeTextureCache.cpp). Bound only for the modes that skip (maximum, minimum, cloud).
layout(binding = UNIT_BLOCK_RANGES) uniform sampler3D u_blockRanges[MAX_LAYERS];
// Per layer (array layer i) and transfer-table entry j: the first entry at or after j whose opacity
// is not zero (TRANSFER_TABLE_SIZE if none), so a range of entries is transparent in one fetch.
layout(binding = UNIT_OPAQUE_FROM) uniform sampler1DArray u_opaqueFrom;

bool layerHas(int i, int flag) { return (u_layers[i].info.y & flag) != 0; }

/// The part of a ray that lies in one layer's box (and its subset box), in the layer's index
/// space. t is the building distance along the unit ray, so it is shared by all layers.
struct Segment {
    vec3 origin;     // eye in index space
    vec3 direction;  // ray direction in index space (not unit)
    vec3 tcOrigin;     // the same ray in texture coordinates: (index + 0.5) / dims ...
    vec3 tcDirection;  // ... so a sample costs one multiply-add
    float t0, t1;
};

vec3 safeDirection(vec3 d) {
    const float eps = 1e-12;
    return vec3(abs(d.x) < eps ? eps : d.x, abs(d.y) < eps ? eps : d.y, abs(d.z) < eps ? eps : d.z);
}

/// Entry and exit of o + t d through the box [lo, hi] (mirrors intersectBox()).
vec2 intersectBox(vec3 o, vec3 d, vec3 lo, vec3 hi) {
    vec3 inv = 1.0 / safeDirection(d);
    vec3 a = (lo - o) * inv;
    vec3 b = (hi - o) * inv;
    vec3 tmin = min(a, b);
    vec3 tmax = max(a, b);
    return vec2(max(max(tmin.x, tmin.y), tmin.z), min(min(tmax.x, tmax.y), tmax.z));
}

/// Mirrors ReferenceRenderer's layerSegment: box, then subset box, clamped to [0, tEnd].
bool layerSegment(int i, vec3 eye, vec3 direction, float tEnd, out Segment s) {
    mat4 m = u_layers[i].buildingToIndex;
    s.origin = (m * vec4(eye, 1.0)).xyz;
    s.direction = mat3(m) * direction;
    vec2 box = intersectBox(s.origin, s.direction, vec3(0.0), u_layers[i].dims.xyz - 1.0);
    s.t0 = max(box.x, 0.0);
    s.t1 = min(box.y, tEnd);
    if (layerHas(i, LAYER_SUBSET)) {
        mat4 l = u_layers[i].buildingToLocal;
        vec2 sub = intersectBox((l * vec4(eye, 1.0)).xyz, mat3(l) * direction, u_layers[i].subsetMin.xyz,
                                u_layers[i].subsetMax.xyz);
        s.t0 = max(s.t0, sub.x);
        s.t1 = min(s.t1, sub.y);
    }
    vec3 invDims = 1.0 / u_layers[i].dims.xyz;
    s.tcOrigin = (s.origin + 0.5) * invDims;
    s.tcDirection = s.direction * invDims;
    return s.t1 > s.t0;
}

/// The texel at texture coordinate tc: the filtered step, or between two time steps (red and
/// green, each filtered) their blend by the layer's weight w: r (1 - w) + g w. A single step's
/// texture reads g = 0 and w = 0, so r comes back exactly. Mirrors RayContext::sampleLayer.
float blendedTexel(int i, vec3 tc) {
    vec2 rg = textureLod(u_volumes[i], tc, u_detailLevel).rg;
    float w = u_layers[i].time.x;
    return rg.x * (1.0 - w) + rg.y * w;
}

// Bricked layers: generated per frame (RaycastProgram.cpp), constant for a literal i.
bool layerIsBricked(int i);

/// The brick holding the lower corner of the trilinear cell at continuous index q (clamped into the
/// box, as the dense sampler's clamp to edge), and q inside that brick's stored voxels (+ 0.5: texel
/// centres). The lower corner is min(floor(q), dims - 2), so the upper one is at most the border:
/// filtering inside one stored brick reads what the dense texture's filtering reads.
ivec3 brickAt(int i, vec3 q, out vec3 inBrick) {
    vec3 dims = u_layers[i].dims.xyz;
    q = clamp(q, vec3(0.0), dims - 1.0);
    ivec3 lower = max(min(ivec3(floor(q)), ivec3(dims) - 2), ivec3(0));
    ivec3 brick = lower / BRICK_SIZE;
    inBrick = q - vec3(brick * BRICK_SIZE) + float(BRICK_BORDER) + 0.5;
    return brick;
}

/// Page-table texel c of brick b (pages.x per brick along x): 0: the step's slot (or -1) and
/// uniform value, the brick's range; 1: the blended step's slot and uniform value, the gradient's
/// slot (or -1); 2: the brick's uniform gradient.
vec4 pageEntry(int i, ivec3 b, int c) {
    return texelFetch(u_blockRanges[i], ivec3(b.x * u_layers[i].pages.x + c, b.y, b.z), 0);
}

/// The pool cell of a page-table slot: cx + 256 cy + 65536 cz (packedSlot in VolumeTextureCache.cpp),
/// unpacked with exact power-of-two scales.
vec3 slotCell(float slot) {
    float z = floor(slot * (1.0 / 65536.0));
    float rest = slot - z * 65536.0;
    float y = floor(rest * (1.0 / 256.0));
    return vec3(rest - y * 256.0, y, z);
}

/// Pool texture coordinate of `slot` at inBrick (`scale`: 1 / the pool's size in texels).
vec3 poolCoordinate(float slot, vec3 inBrick, vec3 scale) {
    return (slotCell(slot) * float(STORED_BRICK_SIZE) + inBrick) * scale;
}

// Streamed layers (bricks beyond the GPU memory budget, VolumeTextureCache.cpp: a stored brick that
// is not resident has the slot -2 and its mean as its value): generated per frame like layerIsBricked.
bool layerStreams(int i);
// Per brick of each streamed layer two flags, cleared before the frame: [0] a stand-in was sampled
// (the brick is wanted), [1] the resident brick was sampled (LRU). Plain stores: every writer writes 1.
layout(std430, binding = BINDING_BRICK_FEEDBACK) buffer BrickFeedback {
    uint u_brickFeedback[];
};

/// Records that a sample of streamed layer i read brick b through the page-table slot `slot`
/// (nothing for a uniform brick, -1).
void noteBrick(int i, ivec3 b, float slot) {
    if (slot > -1.5 && slot < 0.0) return;
    int k = u_layers[i].pages.y + 2 * (b.x + b.y * u_layers[i].pages.z + b.z * u_layers[i].pages.w);
    u_brickFeedback[slot < 0.0 ? k : k + 1] = 1u;
}

/// One step's filtered texel of a bricked layer: the pool's where the brick is stored (slot >= 0),
/// else the brick's one value (streamed: a stand-in for a brick not resident).
float brickTexel(int i, float slot, float uniformValue, vec3 inBrick) {
    if (slot < 0.0) return uniformValue;
    return texture(u_volumes[i], poolCoordinate(slot, inBrick, u_layers[i].bricks.xyz)).r;
}

/// blendedTexel of a bricked layer at continuous index q: both steps through the page table.
float brickedTexel(int i, vec3 q) {
    vec3 inBrick;
    ivec3 b = brickAt(i, q, inBrick);
    vec4 e = pageEntry(i, b, 0);
    if (layerStreams(i)) noteBrick(i, b, e.x);  // (streamed layers have one step)
    float first = brickTexel(i, e.x, e.y, inBrick);
    float w = u_layers[i].time.x;
    if (w == 0.0) return first;  // one step (as the dense texture's r * 1 + 0 * 0)
    vec4 f = pageEntry(i, b, 1);
    return first * (1.0 - w) + brickTexel(i, f.x, f.y, inBrick) * w;
}

/// The precomputed gradient of a bricked layer at q, from its gradient pool (or the brick's one gradient).
vec3 brickedGradient(int i, vec3 q) {
    vec3 inBrick;
    ivec3 b = brickAt(i, q, inBrick);
    float slot = pageEntry(i, b, 1).z;
    if (layerStreams(i)) noteBrick(i, b, slot);
    if (slot < 0.0) return pageEntry(i, b, 2).xyz;  // uniform, or streamed and not resident: the mean
    return texture(u_gradients[i], poolCoordinate(slot, inBrick, 1.0 / vec3(textureSize(u_gradients[i], 0)))).xyz;
}

/// A file layer's data value at continuous grid index q (samples at integer indices, trilinear).
float sampleStored(int i, vec3 q) {
    if (layerIsBricked(i)) return brickedTexel(i, q) * u_layers[i].valueMap.x;
    vec3 dims = u_layers[i].dims.xyz;
    return blendedTexel(i, (q + 0.5) / dims) * u_layers[i].valueMap.x;
}

// Derived layers: an expression of other layers, compiled per frame configuration (RaycastProgram.cpp,
// generateLayerCode). layerIsDerived(i) is constant for a literal i, so a file layer's sampling
// compiles to its texture fetch alone. The CPU mirror is RayContext::sampleLayer.
bool layerIsDerived(int i);
/// Derived layer i's value at continuous index q of its grid: its expression at that building point.
float derivedValue(int i, vec3 q);

float nanValue() { return uintBitsToFloat(0x7fc00000u); }
// The compiler may fold 0 * x or x - x to 0 for any x (Mesa's GLSL optimiser does), so every operation
// tests its operands for NaN (no data, masked, outside an operand's box) and keeps it, as IEEE does on the CPU.
float exprAdd(float a, float b) { return (isnan(a) || isnan(b)) ? nanValue() : a + b; }
float exprSub(float a, float b) { return (isnan(a) || isnan(b)) ? nanValue() : a - b; }
float exprMul(float a, float b) { return (isnan(a) || isnan(b)) ? nanValue() : a * b; }
float exprDiv(float a, float b) { return (isnan(a) || isnan(b)) ? nanValue() : a / b; }
float exprMin(float a, float b) { return (isnan(a) || isnan(b)) ? nanValue() : min(a, b); }
float exprMax(float a, float b) { return (isnan(a) || isnan(b)) ? nanValue() : max(a, b); }
float exprMask(float a, float lo, float hi) { return (a >= lo && a <= hi) ? a : nanValue(); }

/// True if building point p lies in layer j's box (OPERAND_BOX_SLACK index units of rounding allowed);
/// q: p in j's index space.
bool inOperandBox(int j, vec3 p, out vec3 q) {
    q = (u_layers[j].buildingToIndex * vec4(p, 1.0)).xyz;
    return !(any(lessThan(q, vec3(-OPERAND_BOX_SLACK))) || any(greaterThan(q, u_layers[j].dims.xyz - 1.0 + OPERAND_BOX_SLACK)));
}

/// File layer j as an operand at building point p: trilinear in its own index space, NaN outside its box.
float operandValue(int j, vec3 p) {
    vec3 q;
    return inOperandBox(j, p, q) ? sampleStored(j, q) : nanValue();
}

// grad(a) and laplacian(a) of file layer j at building point p, NaN outside its box: finite
// differences one voxel wide along j's grid axes, turned into building space by its normal matrix.
// GLSL mirror of gradientMagnitudeAt and laplacianAt in core/include/bauvox/core/Derivatives.hpp
// (read the reasons there); NaN is tested explicitly, as for the expr* helpers.

float operandGradient(int j, vec3 p) {
    vec3 q;
    if (!inOperandBox(j, p, q)) return nanValue();
    vec3 dims = u_layers[j].dims.xyz;
    q = clamp(q, vec3(0.0), dims - 1.0);
    vec3 g = vec3(0.0);
    for (int a = 0; a < 3; ++a) {
        if (dims[a] < 2.0) continue;
        vec3 lo = q, hi = q;
        lo[a] = max(q[a] - 1.0, 0.0);
        hi[a] = min(q[a] + 1.0, dims[a] - 1.0);
        float upper = sampleStored(j, hi), lower = sampleStored(j, lo);
        if (isnan(upper) || isnan(lower)) return nanValue();
        g[a] = (upper - lower) / (hi[a] - lo[a]);
    }
    return length(mat3(u_layers[j].normalMatrix) * g);
}

float operandLaplacian(int j, vec3 p) {
    vec3 q;
    if (!inOperandBox(j, p, q)) return nanValue();
    vec3 dims = u_layers[j].dims.xyz;
    mat3 toBuilding = mat3(u_layers[j].normalMatrix);
    bvec3 wide = greaterThanEqual(dims, vec3(3.0));
    for (int a = 0; a < 3; ++a) q[a] = wide[a] ? clamp(q[a], 1.0, dims[a] - 2.0) : clamp(q[a], 0.0, max(dims[a] - 1.0, 0.0));
    float centre = sampleStored(j, q);
    if (isnan(centre)) return nanValue();
    float sum = 0.0;
    bool noData = false;
    for (int a = 0; a < 3; ++a) {
        if (!wide[a]) continue;
        vec3 e = vec3(0.0);
        e[a] = 1.0;
        float up = sampleStored(j, q + e), down = sampleStored(j, q - e);
        noData = noData || isnan(up) || isnan(down);
        sum += dot(toBuilding[a], toBuilding[a]) * (up - 2.0 * centre + down);
        for (int b = a + 1; b < 3; ++b) {
            float metric = dot(toBuilding[a], toBuilding[b]);
            if (!wide[b] || metric == 0.0) continue;
            vec3 f = vec3(0.0);
            f[b] = 1.0;
            float pp = sampleStored(j, q + e + f), pm = sampleStored(j, q + e - f);
            float mp = sampleStored(j, q - e + f), mm = sampleStored(j, q - e - f);
            noData = noData || isnan(pp) || isnan(pm) || isnan(mp) || isnan(mm);
            sum += 2.0 * metric * ((pp - pm - mp + mm) * 0.25);
        }
    }
    return noData ? nanValue() : sum;
}

/// prev(a, k): layer s, the hidden copy of an operand k steps earlier (LayerSetup::earlierOf), at
/// building point p; NaN outside its box and where the operand has no step that far back.
float earlierValue(int s, vec3 p) {
    return isnan(u_layers[s].time.y) ? nanValue() : operandValue(s, p);
}

/// rate(a): (operand j - its copy s one step earlier) / the time between them; NaN where either is
/// no data or that time is not positive.
float rateOfChange(int j, int s, vec3 p) {
    float dt = u_layers[s].time.y;
    return dt > 0.0 ? exprDiv(exprSub(operandValue(j, p), operandValue(s, p)), dt) : nanValue();
}

/// The data value of layer i at distance t along the segment's ray (trilinear).
float sampleAt(int i, Segment s, float t) {
    if (layerIsDerived(i)) return derivedValue(i, s.origin + t * s.direction);
    if (layerIsBricked(i)) return brickedTexel(i, s.origin + t * s.direction) * u_layers[i].valueMap.x;
    return blendedTexel(i, s.tcOrigin + t * s.tcDirection) * u_layers[i].valueMap.x;
}

/// The data value at continuous grid index q (samples at integer indices, trilinear).
float sampleLayer(int i, vec3 q) {
    if (layerIsDerived(i)) return derivedValue(i, q);
    return sampleStored(i, q);
}

/// The index-space gradient of the normalised value at q (precomputed central differences).
vec3 sampleGradient(int i, vec3 q) {
    if (layerIsBricked(i)) return brickedGradient(i, q);
    vec3 dims = u_layers[i].dims.xyz;
    return textureLod(u_gradients[i], (q + 0.5) / dims, u_detailLevel).xyz;
}

/// The transfer function of layer i at data value v (mirrors lookupTransfer()).
vec4 transfer(int i, float v) {
    float x = clamp((v - u_layers[i].valueMap.y) * u_layers[i].valueMap.z, 0.0, 1.0);
    float u = (x * float(TRANSFER_TABLE_SIZE - 1) + 0.5) / float(TRANSFER_TABLE_SIZE);
    return texture(u_transferFunctions, vec2(u, float(i)));
}

/// Sample k of n along a segment of the given length: its distance and weight. Samples sit in the
/// middle of each step; the last one in the middle of the remainder, weighted by it.
void sampleLayout(float t0, float len, int k, int n, out float t, out float w) {
    w = (k == n - 1) ? len - float(n - 1) * u_step : u_step;
    t = t0 + float(k) * u_step + 0.5 * w;
}

/// Where sample k < n - 1 sits (a whole step; sampleLayout's t for those, to the last bit), for the
/// loops that take the shorter last sample apart.
float fullStepSample(float t0, int k) {
    return t0 + float(k) * u_step + 0.5 * u_step;
}

/// Samples along a segment: ceil(length / step), at least 1, at most MAX_SAMPLES.
int sampleCount(float len) {
    return min(max(1, int(ceil(len / u_step))), MAX_SAMPLES);
}

// Empty-space skipping (maximum, minimum, cloud): the ray is walked in blocks of SKIP_BLOCK^3 cells
// (a bricked layer's: its bricks, BRICK_SIZE^3) whose value range tells whether any of their
// samples can matter.

/// The edge of layer i's skipping blocks in cells.
float skipBlockSize(int i) { return layerIsBricked(i) ? float(BRICK_SIZE) : SKIP_BLOCK; }

/// The size of layer i's grid of skipping blocks.
ivec3 skipGrid(int i) {
    ivec3 size = textureSize(u_blockRanges[i], 0);
    return layerIsBricked(i) ? ivec3(size.x / u_layers[i].pages.x, size.yz) : size;
}

/// The value range (min, max) of layer i's skipping block b.
vec2 skipRange(int i, ivec3 b) {
    return layerIsBricked(i) ? pageEntry(i, b, 0).zw : texelFetch(u_blockRanges[i], b, 0).xy;
}

/// The block of layer i holding the sample at distance t (`blocks`: skipGrid(i)).
ivec3 skipBlockAt(int i, Segment s, ivec3 blocks, float t) {
    return clamp(ivec3((s.origin + t * s.direction) * (1.0 / skipBlockSize(i))), ivec3(0), blocks - 1);
}

/// The index of the last sample before the first one beyond the exit from the index-space box
/// [lo, hi], for a loop that continues with k + 1. Samples sit at t0 + (k + 0.5) step; the last one
/// of the segment (its step is shorter) is always taken, and the loop always moves on by at least
/// one sample.
int lastSampleInBox(Segment s, vec3 inverseDirection, vec3 lo, vec3 hi, int k, int n) {
    vec3 far = max((lo - s.origin) * inverseDirection, (hi - s.origin) * inverseDirection);
    float tExit = min(min(far.x, far.y), far.z);
    int next = int(floor((tExit - s.t0) * (1.0 / u_step) - 0.5)) + 1;
    return max(k, min(next, n - 1) - 1);
}

/// lastSampleInBox for skipping block @p block of layer i.
int lastSampleInBlock(int i, Segment s, vec3 inverseDirection, ivec3 block, int k, int n) {
    float size = skipBlockSize(i);
    vec3 lo = vec3(block) * size;
    return lastSampleInBox(s, inverseDirection, lo, lo + size, k, n);
}

// The coarse skipping level (dense layers, where layerSkipsCoarse): mip level SKIP_COARSE_LEVEL of
// the block ranges, each texel the range of 4^3 blocks; the last texel along an axis also holds the
// blocks that GL's rounded-down level size leaves over (uploadBlocks in VolumeTextureCache.cpp).
// Generated per frame (RaycastProgram.cpp), constant for a literal i.
bool layerSkipsCoarse(int i);

/// The coarse cell of layer i holding skipping block @p block (`blocks`: skipGrid(i)), and its box
/// [lo, hi] in index space.
ivec3 coarseCellAt(int i, ivec3 block, ivec3 blocks, out vec3 lo, out vec3 hi) {
    ivec3 cells = textureSize(u_blockRanges[i], SKIP_COARSE_LEVEL);
    ivec3 cell = min(block >> SKIP_COARSE_LEVEL, cells - 1);
    ivec3 first = cell << SKIP_COARSE_LEVEL;
    ivec3 end = first + (1 << SKIP_COARSE_LEVEL);
    end = ivec3(cell.x == cells.x - 1 ? blocks.x : end.x, cell.y == cells.y - 1 ? blocks.y : end.y,
                cell.z == cells.z - 1 ? blocks.z : end.z);
    lo = vec3(first) * SKIP_BLOCK;
    hi = vec3(end) * SKIP_BLOCK;
    return cell;
}

/// The value range (min, max) of layer i's coarse cell @p cell.
vec2 coarseRange(int i, ivec3 cell) {
    return texelFetch(u_blockRanges[i], cell, SKIP_COARSE_LEVEL).xy;
}

/// True if layer i's transfer function is fully transparent over the data values [range.x, range.y]
/// (an empty range, a block of only NaN, is transparent too).
bool transparentRange(int i, vec2 range) {
    vec2 x = clamp((range - u_layers[i].valueMap.y) * u_layers[i].valueMap.z, 0.0, 1.0) * float(TRANSFER_TABLE_SIZE - 1);
    int first = int(floor(x.x));
    int last = int(ceil(x.y));
    return texelFetch(u_opaqueFrom, ivec2(first, i), 0).r > float(last);
}
