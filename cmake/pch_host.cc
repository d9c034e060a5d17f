// The translation unit that hosts a precompiled header (cmake/DesignHelpers.cmake,
// design_reuse_pch): the libraries' and the tests' targets reuse what it precompiles.
#ifdef DESIGN_PCH_HOST_MAIN
int main() { return 0; }
#endif
