// The translation unit that hosts the tests' precompiled header (cmake/DesignHelpers.cmake,
// design_reuse_pch). It defines no macro: a macro on the host's command line that the tests do
// not have makes GCC refuse the header for them.
int main() { return 0; }
