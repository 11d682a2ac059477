#version 450
// Does nothing: `bubble bench` times what a dispatch costs on its own.
layout(local_size_x = 1) in;
void main() {}
