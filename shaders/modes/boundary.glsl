// Threshold surfaces: the boundary mode (first rising crossing, opaque), the transparent boundary
// (every crossing, composited) and the two parts of the transparent-opaque boundary.
// The search walks samples at t0, t0 + step, ..., t1 (both ends included); a crossing is refined
// by linear interpolation between the last sample on one side and the first on the other.
// Mirrors firstRisingCrossing / transparentSurfaces in ReferenceRenderer.cpp.

/// The first place along the segment where the value reaches `threshold` from below; a segment
/// that starts at or above the threshold is hit at its start (the box or clip face caps it).
bool firstRisingCrossing(int i, Segment s, vec3 direction, float threshold, bool masked, out float tHit) {
    float len = s.t1 - s.t0;
    int n = sampleCount(len);
    bool previous = false;
    float prevV = 0.0, prevT = 0.0;
    for (int k = 0; k <= n; ++k) {
        float t = k == n ? s.t1 : s.t0 + float(k) * u_step;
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
vec4 transparentSurfaces(int i, Segment s, vec3 direction, float threshold, vec4 colour, vec4 terms, bool masked) {
    float len = s.t1 - s.t0;
    int n = sampleCount(len);
    int maxHits = u_layers[i].info.w;
    int hits = 0;
    vec3 sum = vec3(0.0);
    float transmittance = 1.0;
    bool previous = false;
    float prevV = 0.0, prevT = 0.0;
    for (int k = 0; k <= n && hits < maxHits; ++k) {
        float t = k == n ? s.t1 : s.t0 + float(k) * u_step;
        float v;
        if (!keptValue(i, s, direction, t, masked, v)) {
            previous = false;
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
    }
    float alpha = 1.0 - transmittance;
    return alpha > 0.0 ? vec4(sum / alpha, alpha) : vec4(0.0);
}
