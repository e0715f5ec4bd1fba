// Threshold surfaces: the boundary mode (first rising crossing, opaque), the transparent boundary
// (every crossing, composited) and the two parts of the transparent-opaque boundary.
// The search walks samples at t0, t0 + step, ..., t1 (both ends included); a crossing is refined
// by linear interpolation between the last sample on one side and the first on the other.
// Mirrors firstRisingCrossing / transparentSurfaces in ReferenceRenderer.cpp.

/// The last sample k' >= k (samples at t0 + k' step, k' < n - 1) before the ray leaves @p block.
int lastSurfaceSampleInBlock(int i, Segment s, vec3 inverseDirection, ivec3 block, int k, int n) {
    float size = skipBlockSize(i);
    vec3 lo = vec3(block) * size;
    vec3 far = max((lo - s.origin) * inverseDirection, (lo + size - s.origin) * inverseDirection);
    float tExit = min(min(far.x, far.y), far.z);
    return clamp(int(ceil((tExit - s.t0) * (1.0 / u_step))) - 1, k, n - 2);
}

/// The first place along the segment where the value reaches `threshold` from below; a segment
/// that starts at or above the threshold is hit at its start (the box or clip face caps it).
/// `skipEmpty` (a literal; bricked layers): a brick whose largest value is below the threshold is
/// leapt to its last sample, which the crossing after it interpolates from, so the hit is the same
/// (its other samples are all below the threshold, or NaN, or masked: none is a hit).
bool firstRisingCrossing(int i, Segment s, vec3 direction, float threshold, bool masked, bool skipEmpty, out float tHit) {
    float len = s.t1 - s.t0;
    int n = sampleCount(len);
    bool previous = false;
    float prevV = 0.0, prevT = 0.0;
    vec3 inverseDirection = skipEmpty ? 1.0 / safeDirection(s.direction) : vec3(0.0);
    ivec3 blocks = skipEmpty ? skipGrid(i) : ivec3(0);
    for (int k = 0; k <= n; ++k) {
        float t = k == n ? s.t1 : s.t0 + float(k) * u_step;
        if (skipEmpty && k < n - 1) {
            ivec3 block = skipBlockAt(i, s, blocks, t);
            if (skipRange(i, block).y < threshold) {
                k = lastSurfaceSampleInBlock(i, s, inverseDirection, block, k, n);
                t = s.t0 + float(k) * u_step;
            }
        }
        float v;
        if (!keptValue(i, s, direction, t, masked, v)) {
            previous = false;
            continue;
        }
        if (v >= threshold) {
            tHit = previous ? mix(prevT, t, (threshold - prevV) / (v - prevV)) : t;
            return true;
        }
        previous = true;
        prevV = v;
        prevT = t;
    }
    return false;
}

/// Every crossing of `threshold` (rising and falling) along the segment, shaded with the given
/// material and composited front to back with its opacity; at most maxHits. Returns the
/// contribution as colour and opacity (not premultiplied).
/// `skipEmpty` (a literal; bricked layers): after a sample in a brick whose values all lie on one
/// side of the threshold, the walk goes on at the brick's last sample: the samples between cross
/// nothing (a crossing into the brick was found at the first, one out of it is found from the last).
vec4 transparentSurfaces(int i, Segment s, vec3 direction, float threshold, vec4 colour, vec4 terms, bool masked, bool skipEmpty) {
    float len = s.t1 - s.t0;
    int n = sampleCount(len);
    int maxHits = u_layers[i].info.w;
    int hits = 0;
    vec3 sum = vec3(0.0);
    float transmittance = 1.0;
    bool previous = false;
    float prevV = 0.0, prevT = 0.0;
    vec3 inverseDirection = skipEmpty ? 1.0 / safeDirection(s.direction) : vec3(0.0);
    ivec3 blocks = skipEmpty ? skipGrid(i) : ivec3(0);
    int skipTo = -1;
    for (int k = 0; k <= n && hits < maxHits; ++k) {
        float t = k == n ? s.t1 : s.t0 + float(k) * u_step;
        if (skipEmpty && k < n - 1) {
            ivec3 block = skipBlockAt(i, s, blocks, t);
            vec2 range = skipRange(i, block);
            if (range.y < threshold || range.x >= threshold) skipTo = lastSurfaceSampleInBlock(i, s, inverseDirection, block, k, n);
        }
        float v;
        if (!keptValue(i, s, direction, t, masked, v)) {
            previous = false;
            if (skipTo > k) k = skipTo - 1;
            continue;
        }
        if (previous && ((prevV < threshold) != (v < threshold))) {
            float tc = mix(prevT, t, (threshold - prevV) / (v - prevV));
            vec3 q = s.origin + tc * s.direction;
            vec3 normal = layerNormal(i, q, direction);
            vec3 c = contourOver(i, shadeSurface(colour.rgb, terms, normal, direction), u_eye + tc * direction, tc, direction, normal);
            sum += transmittance * colour.a * c;
            transmittance *= 1.0 - colour.a;
            ++hits;
        }
        previous = true;
        prevV = v;
        prevT = t;
        if (skipTo > k) k = skipTo - 1;
    }
    float alpha = 1.0 - transmittance;
    return alpha > 0.0 ? vec4(sum / alpha, alpha) : vec4(0.0);
}
