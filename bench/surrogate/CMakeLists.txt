# Surrogate benchmarks (docs/SURROGATE.md): accuracy on analytic multi-fidelity cases, fit time against n and the
# parallel starts, and (with compare_peers.py) the side-by-side with scikit-learn and OpenTURNS.
vdt_add_bench(bench_surrogate_accuracy SOURCES bench_accuracy.cpp DEPS vdt::surrogate Eigen3::Eigen)
vdt_add_bench(bench_surrogate_fit SOURCES bench_fit.cpp DEPS vdt::surrogate Eigen3::Eigen)
# The whole KP-2 AeroDB trained (libs/aero_fusion) beside the same kriging fits by scikit-learn in the same run.
vdt_add_bench(bench_trainer SOURCES bench_trainer.cpp DEPS vdt::aero_fusion)
