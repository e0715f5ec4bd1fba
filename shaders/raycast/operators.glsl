// RGBA operators between layers (VoluViz 3.1, section 4.6.1): each layer's contribution A is
// combined with the composite B of the layers below it (after it in the scene's list) by
//   alpha = a_A F_A + a_B F_B,  premultiplied colour = c_A a_A F_A + c_B a_B F_B
// with Porter and Duff's weights (F_A, F_B), or joins the order-free merge of its run,
//   A = 1 - prod(1 - a_i),  C = sum(c_i a_i) / sum(a_i).
// The generated code passes each operator as a literal (RGBA_*), so every call compiles to its own
// equations. The CPU mirror is RgbaStack in core/include/bauvox/core/RgbaOperator.hpp.

/// The composite so far, kept as the merge operator's running sums (so a run of merged layers is
/// order-free); a Porter-Duff operator collapses them into the composite it combines with.
struct Merge {
    vec3 weighted;  // sum of c_i a_i
    float alphaSum;
    float transmittance;  // prod(1 - a_i)
};

void merge(inout Merge m, vec4 c) {
    m.weighted += c.rgb * c.a;
    m.alphaSum += c.a;
    m.transmittance *= 1.0 - c.a;
}

/// (F_A, F_B) of layer A (opacity layerAlpha) op the composite below it (opacity belowAlpha).
vec2 porterDuffWeights(int op, float layerAlpha, float belowAlpha) {
    if (op == RGBA_OVER) return vec2(1.0, 1.0 - layerAlpha);
    if (op == RGBA_IN) return vec2(belowAlpha, 0.0);
    if (op == RGBA_OUT) return vec2(1.0 - belowAlpha, 0.0);
    if (op == RGBA_ATOP) return vec2(belowAlpha, 1.0 - layerAlpha);
    if (op == RGBA_XOR) return vec2(1.0 - belowAlpha, 1.0 - layerAlpha);
    return vec2(1.0, 1.0);  // RGBA_MERGE is not binary: merge() takes it
}

/// m becomes `layer op m` for a contribution with premultiplied colour `premultiplied` and opacity `alpha`.
void composePremultiplied(inout Merge m, vec3 premultiplied, float alpha, int op) {
    if (op == RGBA_MERGE) {
        m.weighted += premultiplied;
        m.alphaSum += alpha;
        m.transmittance *= 1.0 - alpha;
        return;
    }
    float belowAlpha = 1.0 - m.transmittance;
    vec3 below = m.alphaSum > 0.0 ? m.weighted / m.alphaSum * belowAlpha : vec3(0.0);
    vec2 f = porterDuffWeights(op, alpha, belowAlpha);
    m.weighted = premultiplied * f.x + below * f.y;
    m.alphaSum = alpha * f.x + belowAlpha * f.y;
    m.transmittance = 1.0 - m.alphaSum;
}

/// m becomes `c op m` for a layer's contribution c (colour not premultiplied, opacity).
void compose(inout Merge m, vec4 c, int op) {
    if (op == RGBA_MERGE) {
        merge(m, c);
    } else {
        composePremultiplied(m, c.rgb * c.a, c.a, op);
    }
}
