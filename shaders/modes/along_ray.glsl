// Modes 1 and 2 of the prototype and their siblings: accumulation (the integral of the value
// along the segment), maximum, minimum and average, each followed by the transfer function.
// Mirrors integrateAlongRay in ReferenceRenderer.cpp. NaN and hidden samples carry no data.

/// `mode` and `masked` are compile-time constants at every call (the generated per-frame code),
/// so each layer's loop is compiled for its own mode, with the mask tests only where needed.
vec4 integrateAlongRay(int i, Segment s, vec3 direction, int mode, bool masked) {
    float len = s.t1 - s.t0;
    int n = sampleCount(len);
    float sum = 0.0;
    float weightSum = 0.0;
    const float largest = 3.402823e38;
    float extreme = mode == MODE_MINIMUM ? largest : -largest;
    for (int k = 0; k < n; ++k) {
        float t, w;
        sampleLayout(s.t0, len, k, n, t, w);
        float v;
        if (!keptValue(i, s, direction, t, masked, v)) continue;
        sum += v * w;
        weightSum += w;
        extreme = mode == MODE_MINIMUM ? min(extreme, v) : max(extreme, v);
    }
    if (!(weightSum > 0.0)) return vec4(0.0);
    float value = extreme;
    if (mode == MODE_ACCUMULATION) value = sum * u_layers[i].valueMap.w;
    else if (mode == MODE_AVERAGE) value = sum / weightSum;
    return transfer(i, value);
}
