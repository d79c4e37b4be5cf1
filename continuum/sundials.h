#pragma once
// Small owning wrappers of the SUNDIALS objects qflow uses (SUNDIALS 6: context, serial
// vector, band matrix and its direct solver, ARKODE's ARKStep memory); continuum/arkode.h
// sets them up for the conformation solvers. Each releases its
// object in its destructor; none can be copied. A SUNDIALS call that fails throws
// std::runtime_error naming the call and its return flag.
#include <string>

#include <arkode/arkode_arkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunmatrix/sunmatrix_band.h>

namespace qflow::continuum::sundials {

// Throws std::runtime_error("<call> failed with flag <flag>") when flag < 0.
void check(int flag, const char* call);

class Context {
 public:
  Context();
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;
  operator SUNContext() const { return context_; }

 private:
  SUNContext context_ = nullptr;
};

class Vector {
 public:
  Vector(sunindextype length, SUNContext context);
  ~Vector();
  Vector(const Vector&) = delete;
  Vector& operator=(const Vector&) = delete;
  operator N_Vector() const { return vector_; }
  double* data() const { return N_VGetArrayPointer(vector_); }
  sunindextype size() const { return N_VGetLength(vector_); }

 private:
  N_Vector vector_ = nullptr;
};

// A band matrix of upper and lower half-bandwidths (upper, lower) and the band LU solver on it.
class BandSolver {
 public:
  BandSolver(const Vector& model, sunindextype upper, sunindextype lower, SUNContext context);
  ~BandSolver();
  BandSolver(const BandSolver&) = delete;
  BandSolver& operator=(const BandSolver&) = delete;
  SUNMatrix matrix() const { return matrix_; }
  SUNLinearSolver solver() const { return solver_; }

 private:
  SUNMatrix matrix_ = nullptr;
  SUNLinearSolver solver_ = nullptr;
};

// ARKStep integrator memory for a fully implicit problem dy/dt = f_i(t, y).
class ImplicitStepper {
 public:
  ImplicitStepper(ARKRhsFn rhs, double t0, const Vector& y0, SUNContext context);
  ~ImplicitStepper();
  ImplicitStepper(const ImplicitStepper&) = delete;
  ImplicitStepper& operator=(const ImplicitStepper&) = delete;
  void* memory() const { return memory_; }

 private:
  void* memory_ = nullptr;
};

}  // namespace qflow::continuum::sundials
