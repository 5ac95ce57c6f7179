# colimpact - build, test, benchmark, run.  See README.md.
#   make deps      install the Debian packages (only those missing)
#   make / all     build build/colimpact, the core library and the tests
#   make test      deps + build + every test
#   make sanitize  the whole suite under AddressSanitizer + UBSan (leaks too)
#   make fuzz      the libFuzzer harnesses of fuzz/ (clang, ASan + UBSan), each FUZZ_SECONDS (60)
#   make bench     benchmarks: solve speed and accuracy, the peer program, HTTP throughput (wrk)
#   make soak      SOAK_SECONDS (300) of mixed load under wrk, p99 < 50 ms and 0 errors (not in make test)
#   make contract-deps  Node.js/npm where missing, then the locked test tools of tests/contract (npm ci)
#   make contract  Prism's validating proxy (the integration suite's part) and Portman + newman, against the real server
#   make property  the property test with PROPERTY_COUNT (20000) requests, PROPERTY_SEED, PROPERTY_BUDGET
#   make run       deps + build + serve on 127.0.0.1:8080 (cache colimpact.db here)
#   make cluster   3 instances behind HAProxy on 127.0.0.1:18080 (deploy/; README "Running several
#                  instances"); make cluster-status, make cluster-stop
#   make image     the service image docker/Dockerfile (podman --format docker, or docker) on a
#                  Debian 12 base made by debootstrap from Debian's packages (README "The image")
#   make image-test  image-deps + image + tests/integration/test_image.py (fails where it would skip)
#   make install   build/colimpact to $(PREFIX)/bin, man/colimpact.1 to $(PREFIX)/share/man/man1
#   make docs      regenerate docs/ pictures (the README's map, history, sweep, chart from its CSV, figures)
#   make figures   the paper's figures and their statement table (docs/figures/)
#   make chart     the speed-accuracy chart and the failure map (docs/chart.*, docs/failure_map.*)
#   make chart-svg docs/chart.svg drawn again from docs/chart.csv (no timing runs)
#   make format    clang-format every C file (.clang-format); make format-check: CI's check
#   make structure-check  no symbol cycle, no function over the size limits (CI)
#   make clean

CC      ?= cc
BUILD   ?= build
CSTD     = -std=c11 -D_POSIX_C_SOURCE=200809L
WARN     = -Wall -Wextra -Werror -Wshadow -Wstrict-prototypes -Wmissing-prototypes
OPT     ?= -O2 -g -fno-math-errno
# -MMD -MP: each object's header dependencies, written beside it (.d).
CFLAGS  += $(CSTD) $(WARN) $(OPT) -Iinclude -Icore -Iserver -MMD -MP
LDLIBS   = -lgsl -lgslcblas -lm -lpthread
APP_LIBS = -lmicrohttpd -lsqlite3 -lzstd -lz -lcjson -lpthread $(LDLIBS)

DEB_PKGS = gcc make pkg-config libcjson-dev libsqlite3-dev libzstd-dev zlib1g-dev libmicrohttpd-dev \
           libcriterion-dev libgsl-dev curl python3 python3-pytest python3-jsonschema python3-yaml \
           python3-prometheus-client \
           librsvg2-bin groff-base haproxy wrk
# haproxy and wrk: the scale-out tests (tests/integration/test_cluster.py) put
# wrk's load through HAProxy in front of three instances (make cluster).
BENCH_PKGS = wrk
PYTHON   = /usr/bin/python3

CORE_SRC   = $(wildcard core/*.c)
SERVER_SRC = $(filter-out server/main.c,$(wildcard server/*.c))
TEST_SRC   = $(wildcard tests/test_*.c) tests/testutil.c tests/sv_oracle.c
# The bench programs' own logic (the chart's Pareto front) is tested apart:
# the test binary of the service links no bench code.
BENCH_TEST_SRC = $(wildcard tests/bench/test_*.c) bench/pareto.c
CORE_OBJ   = $(CORE_SRC:%.c=$(BUILD)/%.o)
SERVER_OBJ = $(SERVER_SRC:%.c=$(BUILD)/%.o)
TEST_OBJ   = $(TEST_SRC:%.c=$(BUILD)/%.o)
BENCH_TEST_OBJ = $(BENCH_TEST_SRC:%.c=$(BUILD)/%.o)

.PHONY: all deps test check format-check structure-check sanitize fuzz fuzz-build fuzz-run bench soak run clean \
        format docs chart chart-svg figures install contract contract-deps property \
        cluster cluster-stop cluster-status image image-deps image-test

all: $(BUILD)/colimpact $(BUILD)/test_all $(BUILD)/test_bench $(BUILD)/bench_solve $(BUILD)/bench_sweep \
     $(BUILD)/bench_regions $(BUILD)/bench_fe $(BUILD)/bench_batch $(BUILD)/chart \
     $(BUILD)/failure_map $(BUILD)/peer_gsl $(BUILD)/bench_dtoa $(BUILD)/bench_estimate \
     $(BUILD)/paper_figures

deps:
	@missing=""; for p in $(DEB_PKGS) $(EXTRA_PKGS); do \
	  dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  echo "installing:$$missing"; \
	  SUDO=""; [ "$$(id -u)" -ne 0 ] && SUDO=sudo; \
	  $$SUDO apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq --no-install-recommends $$missing; \
	fi

$(BUILD)/%.o: %.c
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -c $< -o $@

-include $(wildcard $(BUILD)/*/*.d $(BUILD)/*/*/*.d)

# Made anew each time: `ar r` would keep the member of a file since renamed.
$(BUILD)/libcolimpact.a: $(CORE_OBJ)
	rm -f $@
	ar rcs $@ $^

$(BUILD)/colimpact: $(BUILD)/server/main.o $(SERVER_OBJ) $(BUILD)/libcolimpact.a
	$(CC) $(CFLAGS) $^ $(APP_LIBS) $(LDFLAGS) -o $@

$(BUILD)/test_all: $(TEST_OBJ) $(SERVER_OBJ) $(BUILD)/libcolimpact.a
	$(CC) $(CFLAGS) $^ -lcriterion $(APP_LIBS) $(LDFLAGS) -o $@

$(BUILD)/test_bench: $(BENCH_TEST_OBJ)
	$(CC) $(CFLAGS) $^ -lcriterion -lm $(LDFLAGS) -o $@

# The batch bench runs the server's batch code in-process: it needs its objects.
$(BUILD)/bench_batch: $(BUILD)/bench/bench_batch.o $(SERVER_OBJ) $(BUILD)/libcolimpact.a
	$(CC) $(CFLAGS) $^ $(APP_LIBS) $(LDFLAGS) -o $@

# The peer program of bench/bench_peer.sh: GSL and libm only, no colimpact code.
$(BUILD)/peer_gsl: $(BUILD)/bench/peer_gsl.o
	$(CC) $(CFLAGS) $^ -lgsl -lgslcblas -lm $(LDFLAGS) -o $@

# The number-writing bench times server/dtoa.c against snprintf, on numbers
# of real answers too (the core library computes them).
$(BUILD)/bench_dtoa: $(BUILD)/bench/bench_dtoa.o $(BUILD)/server/dtoa.o $(BUILD)/libcolimpact.a
	$(CC) $(CFLAGS) $^ -lgsl -lgslcblas -lm $(LDFLAGS) -o $@

$(BUILD)/bench_%: $(BUILD)/bench/bench_%.o $(BUILD)/libcolimpact.a
	$(CC) $(CFLAGS) $^ $(LDLIBS) $(LDFLAGS) -o $@

$(BUILD)/chart: $(BUILD)/bench/chart.o $(BUILD)/bench/chart_data.o $(BUILD)/bench/chart_svg.o \
                $(BUILD)/bench/pareto.o $(BUILD)/server/plot.o $(BUILD)/server/strbuf.o \
                $(BUILD)/server/jsonutil.o $(BUILD)/server/dtoa.o $(BUILD)/libcolimpact.a
	$(CC) $(CFLAGS) $^ $(LDLIBS) $(LDFLAGS) -o $@

# The paper's figures (figures/): the core library and the plotting module.
FIG_SRC = $(wildcard figures/*.c)
$(BUILD)/paper_figures: $(FIG_SRC:%.c=$(BUILD)/%.o) $(BUILD)/server/plot.o $(BUILD)/server/strbuf.o \
                  $(BUILD)/server/jsonutil.o $(BUILD)/server/dtoa.o $(BUILD)/libcolimpact.a
	$(CC) $(CFLAGS) $^ -lcjson $(LDLIBS) $(LDFLAGS) -o $@

figures: $(BUILD)/paper_figures
	mkdir -p docs/figures
	$(BUILD)/paper_figures --out docs/figures

$(BUILD)/failure_map: $(BUILD)/bench/failure_map.o $(BUILD)/libcolimpact.a
	$(CC) $(CFLAGS) $^ $(LDLIBS) $(LDFLAGS) -o $@

# Tests find the binary and the examples through these variables.  The
# Criterion suite, then the HTTP integration tests against the real server
# (-rs: each skipped test's reason is printed).
check: $(BUILD)/colimpact $(BUILD)/test_all $(BUILD)/test_bench $(BUILD)/paper_figures $(BUILD)/chart
	COLIMPACT_BIN=$(BUILD)/colimpact COLIMPACT_TOP=$(CURDIR) $(BUILD)/test_all $(TEST_ARGS)
	$(BUILD)/test_bench $(TEST_ARGS)
	COLIMPACT_BIN=$(CURDIR)/$(BUILD)/colimpact COLIMPACT_TOP=$(CURDIR) PYTHONDONTWRITEBYTECODE=1 \
	  $(PYTHON) -m pytest -q -rs -p no:cacheprovider tests/integration

test: deps
	$(MAKE) all
	$(MAKE) check

# The property test of tests/test_property.c (in make test with its own
# defaults) over more random requests, each estimated up to PROPERTY_BUDGET
# seconds of work; deterministic for PROPERTY_SEED.
PROPERTY_COUNT  ?= 20000
PROPERTY_SEED   ?= 13
PROPERTY_BUDGET ?= 2
property: $(BUILD)/test_all
	PROPERTY_COUNT=$(PROPERTY_COUNT) PROPERTY_SEED=$(PROPERTY_SEED) PROPERTY_BUDGET=$(PROPERTY_BUDGET) \
	  $(BUILD)/test_all --filter 'property/*'

sanitize: deps
	$(MAKE) BUILD=build-san OPT="-O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=all" \
	  LDFLAGS="-fsanitize=address,undefined" TEST_ARGS=--no-early-exit check

# Fuzzing (fuzz/, README "Fuzzing").  The project's objects are built again
# into build-fuzz/ by clang with coverage, ASan and UBSan (-fsanitize=
# fuzzer-no-link, the harnesses linked with -fsanitize=fuzzer); each harness
# then runs FUZZ_SECONDS with its seed corpus fuzz/corpus/<target>/, its
# reproducers fuzz/regressions/<target>/ and the dictionary fuzz/json.dict.
# New corpus entries and crash / leak / timeout inputs go to FUZZ_SCRATCH,
# never into the repository.  An input slower than the target's -timeout
# (seconds, FUZZ_TIMEOUTS) is a failure like a crash.  Every input runs under
# the service's work budget (fuzz.h: refused over it, stopped at its
# deadline); FUZZ_GUARD=0 drops the harnesses' rules on what the budget does
# not count, the size of the answer (fuzz/fuzz_guard.c).  Fails when
# any target failed (all of them are run).  FUZZ_TIMEOUT_FATAL=0 (CI) reports
# a slow input (saved under FUZZ_SCRATCH/artifacts, the target's run ended
# there) without failing: a 60 s random search must not make CI pass or fail
# by chance on inputs that are slow but answered right; crashes, sanitizer
# reports and leaks fail all the same.
FUZZ_SECONDS  ?= 60
FUZZ_BUILD    ?= build-fuzz$(if $(filter 0,$(FUZZ_GUARD)),-noguard)
FUZZ_SCRATCH  ?= $(FUZZ_BUILD)/scratch
FUZZ_TARGETS  ?= solve batch regions sweep classify cache
FUZZ_TIMEOUTS  = solve:10 batch:10 regions:20 sweep:10 classify:20 cache:10
FUZZ_GUARD    ?= 1
FUZZ_TIMEOUT_FATAL ?= 1
FUZZ_ARGS     ?=
FUZZ_PKGS      = clang libclang-rt-14-dev
FUZZ_OPT       = -O1 -g -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,address,undefined \
                 -fno-sanitize-recover=all $(if $(filter 0,$(FUZZ_GUARD)),-DFUZZ_NO_GUARD)
FUZZ_BINS      = $(FUZZ_TARGETS:%=$(BUILD)/fuzz_%)

$(BUILD)/fuzz_%: $(BUILD)/fuzz/fuzz_%.o $(BUILD)/fuzz/fuzz_common.o $(BUILD)/fuzz/fuzz_guard.o \
                 $(SERVER_OBJ) $(BUILD)/libcolimpact.a
	$(CC) $(CFLAGS) -fsanitize=fuzzer,address,undefined $^ $(APP_LIBS) $(LDFLAGS) -o $@

$(BUILD)/fuzz/%.o: fuzz/fuzz.h

fuzz-build: $(FUZZ_BINS)

fuzz:
	$(MAKE) deps EXTRA_PKGS="$(FUZZ_PKGS)"
	$(MAKE) BUILD=$(FUZZ_BUILD) CC=clang OPT="$(FUZZ_OPT)" fuzz-build
	$(MAKE) fuzz-run

fuzz-run:
	@failed=""; \
	for t in $(FUZZ_TARGETS); do \
	  to=10; for x in $(FUZZ_TIMEOUTS); do [ "$${x%%:*}" = "$$t" ] && to=$${x#*:}; done; \
	  dict=-dict=fuzz/json.dict; [ "$$t" = cache ] && dict=; \
	  mkdir -p $(FUZZ_SCRATCH)/$$t $(FUZZ_SCRATCH)/artifacts; \
	  dirs="$(FUZZ_SCRATCH)/$$t fuzz/corpus/$$t"; \
	  [ -d fuzz/regressions/$$t ] && dirs="$$dirs fuzz/regressions/$$t"; \
	  echo "== fuzz_$$t: $(FUZZ_SECONDS) s, -timeout=$$to"; \
	  $(FUZZ_BUILD)/fuzz_$$t -max_total_time=$(FUZZ_SECONDS) -timeout=$$to $$dict \
	       -timeout_exitcode=86 -artifact_prefix=$(FUZZ_SCRATCH)/artifacts/$$t- \
	       -print_final_stats=1 $(FUZZ_ARGS) $$dirs > $(FUZZ_SCRATCH)/$$t.log 2>&1; rc=$$?; \
	  if [ $$rc = 0 ]; then \
	    grep -E '^#[0-9]+.*DONE|stat::average_exec_per_sec|stat::slowest_unit_time_sec' \
	      $(FUZZ_SCRATCH)/$$t.log | tr '\n' ' '; echo; \
	  elif [ $$rc = 86 ] && [ "$(FUZZ_TIMEOUT_FATAL)" = 0 ]; then \
	    grep -E 'Test unit written|^\{' $(FUZZ_SCRATCH)/$$t.log | tail -n 2; \
	    echo "SLOW (reported, not failed: FUZZ_TIMEOUT_FATAL=0): fuzz_$$t found an input over $$to s"; \
	  else \
	    tail -n 60 $(FUZZ_SCRATCH)/$$t.log; echo "FAILED: fuzz_$$t (log $(FUZZ_SCRATCH)/$$t.log)"; \
	    failed="$$failed $$t"; \
	  fi; \
	done; \
	if [ -n "$$failed" ]; then echo "fuzz failed:$$failed"; exit 1; fi

bench:
	$(MAKE) deps EXTRA_PKGS="$(BENCH_PKGS)"
	$(MAKE) all
	$(BUILD)/bench_solve
	$(BUILD)/bench_sweep
	$(BUILD)/bench_regions
	$(BUILD)/bench_fe
	$(BUILD)/bench_batch
	$(BUILD)/bench_estimate
	COLIMPACT_BIN=$(CURDIR)/$(BUILD)/colimpact PEER_BIN=$(CURDIR)/$(BUILD)/peer_gsl bash bench/bench_peer.sh
	$(BUILD)/bench_dtoa
	COLIMPACT_BIN=$(CURDIR)/$(BUILD)/colimpact SERVER_THREADS=2 bash bench/bench_http.sh
	COLIMPACT_BIN=$(CURDIR)/$(BUILD)/colimpact SERVER_THREADS=1 bash bench/bench_http.sh
	$(MAKE) chart

# The soak (tests/soak/soak.sh): the server on a free port and a temporary
# cache, the cache warmed, then wrk (16 connections, this machine) for
# SOAK_SECONDS with the mix of tests/soak/mixed.lua (mostly cheap requests,
# 0.5 % long ones); fails when p99 >= 50 ms or on any 4xx, 5xx or socket
# error.  Not part of make test or CI (COLIMPACT_SOAK=1 runs a 10 s version
# from pytest: tests/integration/test_soak.py).
SOAK_SECONDS ?= 300
soak:
	$(MAKE) deps EXTRA_PKGS="$(BENCH_PKGS)"
	$(MAKE) $(BUILD)/colimpact
	COLIMPACT_BIN=$(CURDIR)/$(BUILD)/colimpact SOAK_SECONDS=$(SOAK_SECONDS) bash tests/soak/soak.sh

# The contract checked by tools nobody here wrote (README "Contract tests").
# Node.js is a test dependency only: Debian's nodejs and npm where npm is
# missing, then tests/contract/package-lock.json's Prism, Portman and newman
# (npm ci, into tests/contract/node_modules).  `make contract` runs the
# integration suite's Prism part (tests/integration/test_prism.py, which
# fails instead of skipping here) and the Portman contract and fuzz tests,
# run by newman against a server it starts (tests/contract/run_contract.py).
CONTRACT_NODE_PKGS = nodejs npm
contract-deps:
	@command -v npm >/dev/null 2>&1 || $(MAKE) deps EXTRA_PKGS="$(CONTRACT_NODE_PKGS)"
	cd tests/contract && SCARF_ANALYTICS=false npm ci --ignore-scripts --no-audit --no-fund --loglevel=error

# contract-deps after deps, not beside it (-j): both may run apt-get.
contract: deps
	$(MAKE) contract-deps
	$(MAKE) $(BUILD)/colimpact
	COLIMPACT_BIN=$(CURDIR)/$(BUILD)/colimpact COLIMPACT_TOP=$(CURDIR) COLIMPACT_REQUIRE_CONTRACT_TOOLS=1 \
	  PYTHONDONTWRITEBYTECODE=1 $(PYTHON) -m pytest -q -p no:cacheprovider tests/integration/test_prism.py
	COLIMPACT_BIN=$(CURDIR)/$(BUILD)/colimpact $(PYTHON) tests/contract/run_contract.py

# The service image (README "The image"), by docker/image.sh.  No registry
# need be reachable: the Debian 12 base is made from Debian's packages by
# docker/base.sh (debootstrap --variant=minbase from DEBIAN_MIRROR, whose apt
# sources the image keeps, then `podman import` as IMAGE_BASE; skipped when
# that tag exists), then docker/Dockerfile is built FROM it.  The engine is
# podman when `podman info` works, else docker when its daemon answers
# (IMAGE_ENGINE=... to choose; docker/engine.sh, which also finds the runtime
# and limits podman can run containers with here); podman builds with
# --format docker, since its default OCI format has no HEALTHCHECK and drops
# it.  With a registry, IMAGE_BASE=debian:bookworm-slim builds on Debian's
# own image instead.  image-test installs podman, debootstrap, podman's
# network stack and runc (for hosts whose cgroups crun refuses) where missing,
# builds, and runs tests/integration/test_image.py with
# COLIMPACT_REQUIRE_IMAGE=1: there a missing engine fails, not skips.
IMAGE         ?= localhost/colimpact:latest
IMAGE_BASE    ?= localhost/colimpact-base:bookworm
DEBIAN_MIRROR ?= http://deb.debian.org/debian
IMAGE_PKGS     = podman debootstrap netavark iptables runc

image:
	IMAGE_ENGINE="$(IMAGE_ENGINE)" bash docker/image.sh $(IMAGE) $(IMAGE_BASE) $(DEBIAN_MIRROR) $(BUILD)/image

image-deps:
	$(MAKE) deps EXTRA_PKGS="$(IMAGE_PKGS)"

image-test: image-deps
	$(MAKE) $(BUILD)/colimpact
	$(MAKE) image
	COLIMPACT_BIN=$(CURDIR)/$(BUILD)/colimpact COLIMPACT_TOP=$(CURDIR) COLIMPACT_REQUIRE_IMAGE=1 \
	  COLIMPACT_IMAGE=$(IMAGE) PYTHONDONTWRITEBYTECODE=1 \
	  $(PYTHON) -m pytest -q -rs -p no:cacheprovider tests/integration/test_image.py tests/integration/test_docker.py

# The binary and its man page (PREFIX /usr/local; DESTDIR for a staged install).
PREFIX ?= /usr/local
install: $(BUILD)/colimpact
	install -d $(DESTDIR)$(PREFIX)/bin $(DESTDIR)$(PREFIX)/share/man/man1
	install -m 755 $(BUILD)/colimpact $(DESTDIR)$(PREFIX)/bin/colimpact
	install -m 644 man/colimpact.1 $(DESTDIR)$(PREFIX)/share/man/man1/colimpact.1

# Serves on 127.0.0.1:8080 with the cache colimpact.db in this directory.
run: deps
	$(MAKE) $(BUILD)/colimpact
	$(BUILD)/colimpact serve --bind 127.0.0.1 --port 8080 --db colimpact.db

# Three instances (ports CLUSTER_PORT+1..+3, caches CLUSTER_RUN/s1.db..) behind
# HAProxy (deploy/haproxy.cfg) on 127.0.0.1:CLUSTER_PORT, in the background:
# deploy/cluster.sh; README "Running several instances".
CLUSTER_PORT ?= 18080
CLUSTER_RUN  ?= $(BUILD)/cluster
cluster: deps
	$(MAKE) $(BUILD)/colimpact
	COLIMPACT_BIN=$(BUILD)/colimpact CLUSTER_PORT=$(CLUSTER_PORT) CLUSTER_RUN=$(CLUSTER_RUN) deploy/cluster.sh start

cluster-stop:
	CLUSTER_PORT=$(CLUSTER_PORT) CLUSTER_RUN=$(CLUSTER_RUN) deploy/cluster.sh stop

cluster-status:
	CLUSTER_PORT=$(CLUSTER_PORT) CLUSTER_RUN=$(CLUSTER_RUN) deploy/cluster.sh status

# The README's pictures (the region map, a history, a sweep).
docs: $(BUILD)/colimpact chart-svg figures
	mkdir -p docs
	echo '{"e":0.01,"alpha":0,"N":1,"m_range":[0.01,1000],"v_range":[0.03,30],"format":"svg"}' | \
	  $(BUILD)/colimpact regions > docs/regions_fig10.svg
	echo '{"model":"first_order","params":{"m":6,"v":1,"e":0.01},"format":"svg"}' | \
	  $(BUILD)/colimpact solve > docs/history_m6.svg
	$(BUILD)/colimpact sweep api/examples/sweep_m_svg.json > docs/sweep_m.svg

# The speed-accuracy chart and the failure map (a few minutes on 2 cores).
chart: $(BUILD)/chart $(BUILD)/failure_map
	mkdir -p docs
	$(BUILD)/chart docs
	$(BUILD)/failure_map docs

# The chart's picture drawn again from the committed docs/chart.csv (seconds).
chart-svg: $(BUILD)/chart
	$(BUILD)/chart --svg-from docs/chart.csv docs

# server/dtoa_tables.h is generated (tools/gen_dtoa_tables.py), aligned as a table.
FORMAT_FILES = $(filter-out server/dtoa_tables.h,$(wildcard include/colimpact/*.h core/*.[ch] server/*.[ch] tests/*.[ch] \
               tests/bench/*.c bench/*.[ch] fuzz/*.[ch] figures/*.[ch]))

format:
	clang-format -i $(FORMAT_FILES)

# The code's shape, checked in CI: no cycle in the objects' symbol graph
# (tools/symbol_cycles.py) and no function over cognitive complexity 40, 100
# lines or 7 parameters but those tools/complexity_allow.txt names with a
# reason (tools/complexity.py; clang-tidy).
structure-check: $(BUILD)/colimpact
	$(PYTHON) tools/symbol_cycles.py $(CORE_OBJ) $(SERVER_OBJ)
	$(PYTHON) tools/complexity.py

# CI's check: every C file as clang-format (.clang-format) writes it.
format-check:
	clang-format --dry-run -Werror $(FORMAT_FILES)

clean:
	rm -rf build build-san build-clang build-fuzz build-fuzz-noguard
