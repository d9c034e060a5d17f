#pragma once
// Declarations of the SLICOT routines this target calls (Debian's libslicot 5.0 ships no C
// header). Fortran calling convention of gfortran ≥ 8 on LP64: every argument by address,
// INTEGER and LOGICAL are 4-byte int, and each CHARACTER argument adds a hidden length
// argument of type size_t at the end, in the order of the character arguments.
// Internal to solvers/hinf: never include this from a public header.

#include <complex>
#include <cstddef>

extern "C" {

// SB10AD (SB10FD with its own γ-iteration) is not declared: Debian's 5.0 build of it reads an
// overwritten Parrott bound (synthesis.cc).

// H∞ suboptimal controller at a given γ by Glover–Doyle formulas.
void sb10fd_(const int* n, const int* m, const int* np, const int* ncon, const int* nmeas,
             const double* gamma, const double* a, const int* lda, const double* b, const int* ldb,
             const double* c, const int* ldc, const double* d, const int* ldd, double* ak,
             const int* ldak, double* bk, const int* ldbk, double* ck, const int* ldck, double* dk,
             const int* lddk, double* rcond, const double* tol, int* iwork, double* dwork,
             const int* ldwork, int* bwork, int* info);

// L∞ norm of a (descriptor) state-space system.
void ab13dd_(const char* dico, const char* jobe, const char* equil, const char* jobd, const int* n,
             const int* m, const int* p, double* fpeak, double* a, const int* lda, double* e,
             const int* lde, double* b, const int* ldb, double* c, const int* ldc, double* d,
             const int* ldd, double* gpeak, const double* tol, int* iwork, double* dwork,
             const int* ldwork, std::complex<double>* cwork, const int* lcwork, int* bwork,
             int* info, std::size_t dico_len, std::size_t jobe_len, std::size_t equil_len,
             std::size_t jobd_len);

// Regular pencil λB_f − A_f whose generalised eigenvalues are the invariant zeros.
void ab08nd_(const char* equil, const int* n, const int* m, const int* p, const double* a,
             const int* lda, const double* b, const int* ldb, const double* c, const int* ldc,
             const double* d, const int* ldd, int* nu, int* rank, int* dinfz, int* nkror,
             int* nkrol, int* infz, int* kronr, int* kronl, double* af, const int* ldaf, double* bf,
             const int* ldbf, const double* tol, int* iwork, double* dwork, const int* ldwork,
             int* info, std::size_t equil_len);

}  // extern "C"
