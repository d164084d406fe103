"""The Python overhead of issue 16: a batch solve's wall time against the time spent inside the
solves, and a tracker step's wall time against its solve (docs/benchmarks.md, "Python bindings").

    python crates/kinetik-py/examples/bench_overhead.py
"""
import time, numpy as np, kinetik, statistics
r = kinetik.Robot.builtin("panda")
rng = np.random.default_rng(11)
lim = r.limits
qs = rng.uniform(lim[:,0]+1e-3, lim[:,1]-1e-3, size=(1000, 7))
targets = r.fk(qs)
ratios = []
for rep in range(5):
    t0 = time.perf_counter(); s = r.solve(targets); wall = time.perf_counter() - t0
    inside = s.solve_ns.sum() / 1e9
    ratios.append(wall / inside)
    print(f"rep {rep}: wall {wall*1e6/1000:.2f} us/target, sum of solves {inside*1e6/1000:.2f} us/target, ratio {wall/inside:.4f}, success {s.success.mean():.3f}")
print("median ratio", statistics.median(ratios))
# tracker: a smooth path, one step per call
path = np.array([[0.2*np.sin(0.01*k + i) for i in range(7)] for k in range(3000)])
path = np.clip(path, lim[:,0]+1e-3, lim[:,1]-1e-3)
tg = r.fk(path)
for rep in range(3):
    tr = r.tracker(path[0])
    inside = 0
    t0 = time.perf_counter()
    for t in tg[1:]:
        tr.step(t)
        inside += tr.solve_ns
    n = len(tg) - 1
    print(f"tracker.step: {(time.perf_counter()-t0)*1e6/n:.2f} us per frame (wall, Python loop), {inside/1e3/n:.2f} us in the solve")
