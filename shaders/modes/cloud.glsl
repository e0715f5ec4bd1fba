// Mode 7: emission-absorption compositing of TF-classified samples, front to back, lit by the
// gradient, with early ray termination. A sample's TF opacity a refers to a path of the layer's
// reference step; over a step of length w it becomes 1 - (1 - a)^(w / reference), so the picture
// does not change with the step. Lighting is weighted by the gradient's size (full where the
// normalised value changes by 2% or more per voxel) so flat regions keep their plain TF colour.
// Mirrors cloudSample / integrateCloud / integrateInterleavedClouds in ReferenceRenderer.cpp.

/// One cloud sample of layer i at distance t weighted by path length w: premultiplied colour and opacity.
vec4 cloudSample(int i, Segment s, vec3 direction, float t, float w) {
    if (!sampleKept(i, u_eye + t * direction)) return vec4(0.0);
    vec3 q = s.origin + t * s.direction;
    float v = sampleLayer(i, q);
    if (isnan(v)) return vec4(0.0);
    vec4 tf = transfer(i, v);
    if (tf.a <= 0.0) return vec4(0.0);
    float a = 1.0 - pow(1.0 - min(tf.a, 1.0), w / u_layers[i].dims.w);
    vec3 c = tf.rgb;
    if (layerHas(i, LAYER_LIGHTING)) {
        vec3 g = sampleGradient(i, q);
        float weight = clamp(length(g) * 50.0, 0.0, 1.0);
        vec3 lit = shadeSurface(c, u_layers[i].surfaceTerms, layerNormal(i, q, direction), direction);
        c = mix(c, lit, weight);
    }
    return vec4(c * a, a);
}

const float CLOUD_OPAQUE = 0.995;  // early ray termination

vec4 integrateCloud(int i, Segment s, vec3 direction) {
    float len = s.t1 - s.t0;
    int n = sampleCount(len);
    vec3 sum = vec3(0.0);
    float transmittance = 1.0;
    for (int k = 0; k < n && transmittance > 1.0 - CLOUD_OPAQUE; ++k) {
        float t, w;
        sampleLayout(s.t0, len, k, n, t, w);
        vec4 c = cloudSample(i, s, direction, t, w);
        sum += transmittance * c.rgb;
        transmittance *= 1.0 - c.a;
    }
    float alpha = 1.0 - transmittance;
    return alpha > 0.0 ? vec4(sum / alpha, alpha) : vec4(0.0);
}

/// All cloud layers marched together over the union of their segments; at each step the samples
/// of the layers present there are merged (A = 1 - prod(1 - a_i), C = sum(c_i a_i) / sum(a_i)) and
/// composited front to back, so overlapping clouds occlude each other in depth order.
vec4 integrateInterleavedClouds(vec3 direction, float tEnd) {
    Segment segments[MAX_LAYERS];
    bool present[MAX_LAYERS];
    float t0 = 3.402823e38, t1 = -3.402823e38;
    for (int i = 0; i < u_layerCount; ++i) {
        present[i] = layerHas(i, LAYER_DRAWN) && u_layers[i].info.x == MODE_CLOUD &&
                     layerSegment(i, u_eye, direction, tEnd, segments[i]);
        if (present[i]) {
            t0 = min(t0, segments[i].t0);
            t1 = max(t1, segments[i].t1);
        }
    }
    if (!(t1 > t0)) return vec4(0.0);
    float len = t1 - t0;
    int n = sampleCount(len);
    vec3 sum = vec3(0.0);
    float transmittance = 1.0;
    for (int k = 0; k < n && transmittance > 1.0 - CLOUD_OPAQUE; ++k) {
        float t, w;
        sampleLayout(t0, len, k, n, t, w);
        vec3 weighted = vec3(0.0);
        float alphaSum = 0.0, keep = 1.0;
        for (int i = 0; i < u_layerCount; ++i) {
            if (!present[i] || t < segments[i].t0 || t > segments[i].t1) continue;
            vec4 c = cloudSample(i, segments[i], direction, t, w);
            weighted += c.rgb;  // premultiplied: c_i a_i
            alphaSum += c.a;
            keep *= 1.0 - c.a;
        }
        float a = 1.0 - keep;
        if (a <= 0.0) continue;
        sum += transmittance * (weighted / alphaSum) * a;
        transmittance *= keep;
    }
    float alpha = 1.0 - transmittance;
    return alpha > 0.0 ? vec4(sum / alpha, alpha) : vec4(0.0);
}
