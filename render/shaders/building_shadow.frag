// Buildings into the sun's depth map: depth only.
void main() {}
