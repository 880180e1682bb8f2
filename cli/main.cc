#include <cstdio>
int main() { std::puts("roverloop"); return 0; }
