// SPDX-License-Identifier: MIT
#pragma once
/// \file detail/kinsol.hpp
/// RAII owner of one KINSOL instance for a small dense system (SUNDIALS 6 or 7).

#include <kinsol/kinsol.h>
#include <nvector/nvector_serial.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cstdio>
#include <new>

// SUNDIALS 7 takes a SUNComm for the context and reports errors through the context's handler stack; SUNDIALS 6
// takes a void* and a per-solver handler (KINSetErrHandlerFn, removed in 7). Both are in the supported range of
// cmake/terrawheelConfig.cmake.in.
#if !defined(SUNDIALS_VERSION_MAJOR) || SUNDIALS_VERSION_MAJOR < 6 || SUNDIALS_VERSION_MAJOR > 7
#error "terrawheel needs SUNDIALS 6.x or 7.x"
#endif

namespace terrawheel {
namespace detail {

/// Context, vectors, dense matrix, dense linear solver and KINSOL memory, created once and reused.
/// Each instance has its own SUNContext and its own error handler, so instances on different threads share
/// nothing (no process-wide error stream, no lock).
class Kinsol {
 public:
  using Residual = int (*)(N_Vector, N_Vector, void*);
  using Jacobian = int (*)(N_Vector, N_Vector, SUNMatrix, void*, N_Vector, N_Vector);

  /// A Newton solver for n unknowns with an exact Jacobian: stops at the max-norm `tolerance` of the residuals,
  /// and limits each Newton step to `max_step` (scaled) so the iterates stay near the branch they start on.
  Kinsol(int n, Residual residual, Jacobian jacobian, void* user_data, double tolerance, double max_step) {
#if SUNDIALS_VERSION_MAJOR >= 7
    if (SUNContext_Create(SUN_COMM_NULL, &ctx_) != 0) throw std::bad_alloc();
    // only this handler: the default one would print every error of a failed corrector to stderr
    SUNContext_ClearErrHandlers(ctx_);
    SUNContext_PushErrHandler(ctx_, &Kinsol::on_error, this);
#else
    if (SUNContext_Create(nullptr, &ctx_) != 0) throw std::bad_alloc();
#endif
    u_ = N_VNew_Serial(n, ctx_);
    scale_ = N_VNew_Serial(n, ctx_);
    jac_ = SUNDenseMatrix(n, n, ctx_);
    ls_ = u_ && jac_ ? SUNLinSol_Dense(u_, jac_, ctx_) : nullptr;
    mem_ = KINCreate(ctx_);
    if (!u_ || !scale_ || !jac_ || !ls_ || !mem_) {
      release();
      throw std::bad_alloc();
    }
    N_VConst(1.0, scale_);
#if SUNDIALS_VERSION_MAJOR < 7
    KINSetErrHandlerFn(mem_, &Kinsol::on_error, this);
#endif
    KINInit(mem_, residual, u_);
    KINSetUserData(mem_, user_data);
    KINSetLinearSolver(mem_, ls_, jac_);
    KINSetJacFn(mem_, jacobian);
    KINSetFuncNormTol(mem_, tolerance);
    KINSetScaledStepTol(mem_, 1e-15);
    KINSetMaxSetupCalls(mem_, 1);  // exact Newton: the Jacobian comes with every residual evaluation
    KINSetMaxNewtonStep(mem_, max_step);
  }
  Kinsol(const Kinsol&) = delete;
  Kinsol& operator=(const Kinsol&) = delete;
  ~Kinsol() { release(); }

  double* u() const noexcept { return N_VGetArrayPointer(u_); }

  /// Solves from the current content of u() in at most `max_iterations` Newton iterations; returns KINSOL's flag
  /// and adds the iterations taken to `iterations`.
  int solve(int max_iterations, int& iterations) noexcept {
    message_[0] = '\0';
    KINSetNumMaxIters(mem_, max_iterations);
    const int flag = KINSol(mem_, u_, KIN_LINESEARCH, scale_, scale_);
    long int nni = 0;
    KINGetNumNonlinSolvIters(mem_, &nni);
    iterations += static_cast<int>(nni);
    return flag;
  }

  /// KINSOL's message for the last error or warning ("" if none).
  const char* message() const noexcept { return message_; }

 private:
#if SUNDIALS_VERSION_MAJOR >= 7
  static void on_error(int, const char* function, const char*, const char* msg, SUNErrCode code, void* self,
                       SUNContext) {
    std::snprintf(static_cast<Kinsol*>(self)->message_, sizeof message_, "KINSOL %s (flag %d): %s", function,
                  static_cast<int>(code), msg);
  }
#else
  static void on_error(int code, const char* module, const char* function, char* msg, void* self) {
    std::snprintf(static_cast<Kinsol*>(self)->message_, sizeof message_, "%s %s (flag %d): %s", module, function,
                  code, msg);
  }
#endif

  void release() noexcept {
    if (mem_) KINFree(&mem_);
    if (ls_) SUNLinSolFree(ls_);
    if (jac_) SUNMatDestroy(jac_);
    if (scale_) N_VDestroy(scale_);
    if (u_) N_VDestroy(u_);
    if (ctx_) SUNContext_Free(&ctx_);
  }

  SUNContext ctx_ = nullptr;
  N_Vector u_ = nullptr, scale_ = nullptr;
  SUNMatrix jac_ = nullptr;
  SUNLinearSolver ls_ = nullptr;
  void* mem_ = nullptr;
  char message_[512] = "";
};

}  // namespace detail
}  // namespace terrawheel
