// Field pass 2: both sums interpolated bilinearly at the pixel centre from the accumulation
// grid (texel (i, j) holds them at the field's pixel coordinate u_scale (i - 1/2, j - 1/2),
// one texel beyond the field on every side; with u_scale = 1 the pixel's own texel, exactly),
// then the Shepard normalisation A = sum V A W / sum V W and the colour map.
uniform sampler2D u_accum;     // RG32F: sum V A W, sum V W
uniform float u_scale;         // pixels per texel of u_accum: 1, 2 or 4
uniform float u_margin_px;     // the colour target's border around the field [pixels]
uniform float u_range_min;     // value at t = 0
uniform float u_range_max;     // value at t = 1
uniform float u_min_weight;    // below this sum V W the pixel is empty space
uniform vec3 u_background;

out vec4 o_colour;

void main() {
  vec2 p = gl_FragCoord.xy - vec2(u_margin_px);  // the field's pixel coordinate
  vec2 sums;
  if (u_scale == 1.0) {
    sums = texelFetch(u_accum, ivec2(floor(p)) + 1, 0).rg;
  } else {
    vec2 u = p / u_scale + 0.5;  // texel centres at whole u
    vec2 base = floor(u);
    vec2 f = u - base;
    ivec2 last = textureSize(u_accum, 0) - 1;
    ivec2 i0 = clamp(ivec2(base), ivec2(0), last);
    ivec2 i1 = clamp(ivec2(base) + 1, ivec2(0), last);
    vec2 s00 = texelFetch(u_accum, i0, 0).rg;
    vec2 s10 = texelFetch(u_accum, ivec2(i1.x, i0.y), 0).rg;
    vec2 s01 = texelFetch(u_accum, ivec2(i0.x, i1.y), 0).rg;
    vec2 s11 = texelFetch(u_accum, i1, 0).rg;
    sums = mix(mix(s00, s10, f.x), mix(s01, s11, f.x), f.y);
  }
  if (sums.g <= u_min_weight) {
    o_colour = vec4(u_background, 1.0);
    return;
  }
  float value = sums.r / sums.g;
  o_colour = vec4(colormap((value - u_range_min) / (u_range_max - u_range_min)), 1.0);
}
