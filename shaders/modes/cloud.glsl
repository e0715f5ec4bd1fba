// Mode 7: emission-absorption compositing of TF-classified samples, front to back, lit by the
// gradient, with early ray termination. A sample's TF opacity a refers to a path of the layer's
// reference step; over a step of length w it becomes 1 - (1 - a)^(w / reference). prepareFrame
// stores the table of a cloud layer already corrected for the frame's step, so only the shorter
// last sample of a ray needs a pow(). The picture does not change with the step. Lighting is
// weighted by the gradient's size (full where the normalised value changes by 2% or more per voxel)
// so flat regions keep their plain TF colour.
// Mirrors cloudSample / integrateCloud in ReferenceRenderer.cpp; the interleaved march over several
// cloud layers is generated per frame (render/src/RaycastProgram.cpp).

const float CLOUD_OPAQUE = 0.995;  // early ray termination

/// One cloud sample of layer i at distance t weighted by path length w: premultiplied colour and
/// opacity. `fullStep` (a literal) says w is u_step: no pow() then, which matters because a GPU
/// without real branches (llvmpipe) would otherwise evaluate the pow for every sample.
vec4 cloudSample(int i, Segment s, vec3 direction, float t, float w, bool masked, bool lighting, bool fullStep) {
    float v;
    if (!keptValue(i, s, direction, t, masked, v)) return vec4(0.0);
    vec4 tf = transfer(i, v);
    if (tf.a <= 0.0) return vec4(0.0);
    float a = fullStep || w == u_step ? tf.a : 1.0 - pow(1.0 - min(tf.a, 1.0), w / u_step);
    vec3 c = tf.rgb;
    if (lighting) {
        vec3 q = s.origin + t * s.direction;
        vec3 g = sampleGradient(i, q);
        float weight = clamp(length(g) * 50.0, 0.0, 1.0);
        vec3 lit = shadeSurface(c, u_layers[i].surfaceTerms, layerNormal(i, q, direction), direction);
        c = mix(c, lit, weight);
    }
    return vec4(c * a, a);
}

/// One sample k < n - 1 of the cloud march (see integrateCloud): with `skipEmpty`, past the block
/// holding it (k: its last sample) when the transfer function makes the block transparent.
void cloudWalkStep(int i, Segment s, vec3 direction, bool masked, bool lighting, bool skipEmpty, vec3 inverseDirection, ivec3 blocks,
                   int n, inout int k, inout vec3 sum, inout float transmittance) {
    float t = fullStepSample(s.t0, k);
    // Empty-space skipping: blocks the transfer function makes transparent add nothing.
    if (skipEmpty) {
        ivec3 block = skipBlockAt(i, s, blocks, t);
        if (transparentRange(i, skipRange(i, block))) {
            k = lastSampleInBlock(i, s, inverseDirection, block, k, n);
            return;
        }
    }
    vec4 c = cloudSample(i, s, direction, t, u_step, masked, lighting, true);
    sum += transmittance * c.rgb;
    transmittance *= 1.0 - c.a;
}

/// `skipEmpty` (a literal): leave out blocks the transfer function makes transparent.
vec4 integrateCloud(int i, Segment s, vec3 direction, bool masked, bool lighting, bool skipEmpty) {
    float len = s.t1 - s.t0;
    int n = sampleCount(len);
    vec3 sum = vec3(0.0);
    float transmittance = 1.0;
    vec3 inverseDirection = 1.0 / safeDirection(s.direction);
    ivec3 blocks = skipEmpty ? skipGrid(i) : ivec3(1);
    // Every sample but the last spans a whole step (sampleLayout); the last one follows the loop.
    if (skipEmpty && layerSkipsCoarse(i)) {
        // The coarse level: the march goes per coarse cell (its samples k..kEnd); a cell the
        // transfer function makes transparent is left in one leap, the blocks of the others walked.
        int k = 0;
        while (k < n - 1 && transmittance > 1.0 - CLOUD_OPAQUE) {
            vec3 lo, hi;
            ivec3 cell = coarseCellAt(i, skipBlockAt(i, s, blocks, fullStepSample(s.t0, k)), blocks, lo, hi);
            int kEnd = lastSampleInBox(s, inverseDirection, lo, hi, k, n);
            if (transparentRange(i, coarseRange(i, cell))) {
                k = kEnd + 1;
                continue;
            }
            for (; k <= kEnd && transmittance > 1.0 - CLOUD_OPAQUE; ++k) {
                cloudWalkStep(i, s, direction, masked, lighting, true, inverseDirection, blocks, n, k, sum, transmittance);
            }
        }
    } else {
        for (int k = 0; k < n - 1 && transmittance > 1.0 - CLOUD_OPAQUE; ++k) {
            cloudWalkStep(i, s, direction, masked, lighting, skipEmpty, inverseDirection, blocks, n, k, sum, transmittance);
        }
    }
    if (transmittance > 1.0 - CLOUD_OPAQUE) {
        float t, w;
        sampleLayout(s.t0, len, n - 1, n, t, w);
        vec4 c = cloudSample(i, s, direction, t, w, masked, lighting, false);
        sum += transmittance * c.rgb;
        transmittance *= 1.0 - c.a;
    }
    float alpha = 1.0 - transmittance;
    return alpha > 0.0 ? vec4(sum / alpha, alpha) : vec4(0.0);
}

