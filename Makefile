# huntmap: `make run` builds and runs the main job on the criterion parameters; `make test`
# builds and runs the tests.
CARGO ?= cargo
BIN := target/release/huntmap

.PHONY: build run check-results scans disturbance diagrams test test-long test-slurm bench bench-peer fmt clippy clean-results

build:
	$(CARGO) build --release --bin huntmap

# The criterion parameters, new wheels: linear critical speed and the bifurcation diagram in v
# from 30 to 170 m/s, ramped up and down (the paper's Fig. 3).
run: build
	mkdir -p results/criterion-new
	$(BIN) critical --preset new --json > results/criterion-new/critical.json
	$(BIN) critical --preset worn --json > results/criterion-worn-critical.json
	$(BIN) diagram --preset new --axis v --from 30 --to 170 --step 0.1 --both --out results/criterion-new
	$(BIN) scan scans/quick-vkpy.toml --out results/quick-vkpy --fresh

# The committed quick map against the same scan run now by this binary, byte for byte.
check-results: build
	rm -rf target/check-results
	$(BIN) scan scans/quick-vkpy.toml --out target/check-results/quick-vkpy
	cmp target/check-results/quick-vkpy/cells.csv results/quick-vkpy/cells.csv
	cmp target/check-results/quick-vkpy/boundaries.csv results/quick-vkpy/boundaries.csv

# Every figure scan (Figs. 12, 15, 17, 19, 21; about 10 minutes each on 2 cores). A stopped
# scan resumes where it stopped when this is run again.
FIGURE_SCANS := $(filter-out %-full.toml scans/quick-% scans/disturbance-%,$(wildcard scans/*.toml))
scans: build
	for f in $(FIGURE_SCANS); do $(BIN) scan $$f || exit 1; done

# The critical disturbance amplitude of the criterion bogie (about 2 minutes on 2 cores): A_min(v)
# of the leading wheelset's lateral displacement (and of the linear mode) from below the fold to
# above v_L, new and worn wheels, with the unstable orbit at 100 m/s checked; the (v, K_py) maps.
disturbance: build
	$(BIN) disturbance --preset new --axis v --from 86 --to 108 --points 45 --out results/disturbance-new --force
	$(BIN) disturbance --preset new --axis v --from 86 --to 108 --points 45 --family mode --out results/disturbance-new-mode --force
	$(BIN) disturbance --preset worn --axis v --from 50 --to 76 --points 53 --out results/disturbance-worn --force
	$(BIN) disturbance --preset new --v 100 --json --out results/disturbance-new-v100 --force > /dev/null
	$(BIN) scan scans/disturbance-vkpy.toml --fresh
	$(BIN) scan scans/disturbance-vkpy-worn.toml --fresh

# The paper's bifurcation diagrams (Figs. 3, 8, 10, 11, 13, 14, 16, 18, 20, 22), one spec per panel,
# each into results/<name>/.
DIAGRAM_SPECS := $(wildcard scans/diagrams/*.toml)
diagrams: build
	for f in $(DIAGRAM_SPECS); do $(BIN) diagram --spec $$f || exit 1; done

test:
	$(CARGO) test --workspace

# Long checks (minutes): the #[ignore]d tests.
test-long:
	$(CARGO) test --workspace --release -- --ignored

# A real one-node Slurm cluster on localhost (root; installs Debian's slurm and munge packages):
# a quick scan as a 4-task array plus its merge job, identical to the scan run locally.
test-slurm: build
	bash tests/slurm.sh

# criterion benchmarks, then the peer comparison (bench/run.py: huntmap against the same model
# in Python with scipy/numba; creates bench/.venv from PyPI on first use).
bench: build
	$(CARGO) bench --workspace
	$(MAKE) bench-peer

bench-peer: build
	python3 bench/run.py

fmt:
	$(CARGO) fmt --all

clippy:
	$(CARGO) clippy --workspace --all-targets
