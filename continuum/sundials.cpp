#include "continuum/sundials.h"

#include <stdexcept>

namespace qflow::continuum::sundials {

void check(int flag, const char* call) {
  if (flag < 0) throw std::runtime_error(std::string(call) + " failed with flag " + std::to_string(flag));
}

template <class T>
T* require(T* object, const char* call) {
  if (object == nullptr) throw std::runtime_error(std::string(call) + " returned no object");
  return object;
}

Context::Context() { check(SUNContext_Create(nullptr, &context_), "SUNContext_Create"); }
Context::~Context() { SUNContext_Free(&context_); }

Vector::Vector(sunindextype length, SUNContext context)
    : vector_(require(N_VNew_Serial(length, context), "N_VNew_Serial")) {}
Vector::~Vector() { N_VDestroy(vector_); }

BandSolver::BandSolver(const Vector& model, sunindextype upper, sunindextype lower, SUNContext context)
    : matrix_(require(SUNBandMatrix(model.size(), upper, lower, context), "SUNBandMatrix")),
      solver_(require(SUNLinSol_Band(model, matrix_, context), "SUNLinSol_Band")) {}
BandSolver::~BandSolver() {
  SUNLinSolFree(solver_);
  SUNMatDestroy(matrix_);
}

ImplicitStepper::ImplicitStepper(ARKRhsFn rhs, double t0, const Vector& y0, SUNContext context)
    : memory_(require(ARKStepCreate(nullptr, rhs, t0, y0, context), "ARKStepCreate")) {}
ImplicitStepper::~ImplicitStepper() { ARKStepFree(&memory_); }

}  // namespace qflow::continuum::sundials
