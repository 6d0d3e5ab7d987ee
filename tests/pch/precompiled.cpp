// The program the tests' precompiled header is built with (tests/CMakeLists.txt); it does nothing
// and no test runs it.
int main() {
    return 0;
}
