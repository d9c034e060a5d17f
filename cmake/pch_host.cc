// The translation unit that hosts the libraries' precompiled header (cmake/DesignHelpers.cmake,
// design_reuse_pch): every library target reuses what it precompiles.
