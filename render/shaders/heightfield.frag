in float vHeight;
out vec4 oHeight;
void main() { oHeight = vec4(vHeight, 0.0, 0.0, 1.0); }
