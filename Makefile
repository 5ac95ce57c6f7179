# colimpact - build, test, benchmark, run.  See README.md.
#   make deps      install the Debian packages (only those missing)
#   make / all     build build/colimpact, the core library and the tests
#   make test      deps + build + every test
#   make sanitize  the whole suite under AddressSanitizer + UBSan (leaks too)
#   make bench     benchmarks: solve speed and accuracy, the peer program, HTTP throughput (wrk)
#   make run       deps + build + serve on 127.0.0.1:8080 (cache colimpact.db here)
#   make docs      regenerate docs/ (the README's region map)
#   make chart     the speed-accuracy chart and the failure map (docs/chart.*, docs/failure_map.*)
#   make format    clang-format every C file (.clang-format)
#   make clean

CC      ?= cc
BUILD   ?= build
CSTD     = -std=c11 -D_POSIX_C_SOURCE=200809L
WARN     = -Wall -Wextra -Werror -Wshadow -Wstrict-prototypes -Wmissing-prototypes
OPT     ?= -O2 -g -fno-math-errno
CFLAGS  += $(CSTD) $(WARN) $(OPT) -Icore -Iserver
LDLIBS   = -lgsl -lgslcblas -lm -lpthread
APP_LIBS = -lmicrohttpd -lsqlite3 -lzstd -lcjson -lpthread $(LDLIBS)

DEB_PKGS = gcc make pkg-config libcjson-dev libsqlite3-dev libzstd-dev libmicrohttpd-dev \
           libcriterion-dev libgsl-dev curl python3 python3-pytest python3-jsonschema python3-yaml
BENCH_PKGS = wrk
PYTHON   = /usr/bin/python3

CORE_SRC   = $(wildcard core/*.c)
SERVER_SRC = $(filter-out server/main.c,$(wildcard server/*.c))
TEST_SRC   = $(wildcard tests/test_*.c) tests/testutil.c tests/sv_oracle.c bench/pareto.c
CORE_OBJ   = $(CORE_SRC:%.c=$(BUILD)/%.o)
SERVER_OBJ = $(SERVER_SRC:%.c=$(BUILD)/%.o)
TEST_OBJ   = $(TEST_SRC:%.c=$(BUILD)/%.o)
HEADERS    = $(wildcard core/*.h server/*.h tests/*.h bench/*.h)

.PHONY: all deps test check sanitize bench run clean format docs chart

all: $(BUILD)/colimpact $(BUILD)/test_all $(BUILD)/bench_solve $(BUILD)/bench_sweep \
     $(BUILD)/bench_regions $(BUILD)/bench_fe $(BUILD)/bench_batch $(BUILD)/chart \
     $(BUILD)/failure_map $(BUILD)/peer_gsl $(BUILD)/bench_dtoa

deps:
	@missing=""; for p in $(DEB_PKGS) $(EXTRA_PKGS); do \
	  dpkg -s $$p >/dev/null 2>&1 || missing="$$missing $$p"; done; \
	if [ -n "$$missing" ]; then \
	  echo "installing:$$missing"; \
	  SUDO=""; [ "$$(id -u)" -ne 0 ] && SUDO=sudo; \
	  $$SUDO apt-get update -qq && \
	  DEBIAN_FRONTEND=noninteractive $$SUDO apt-get install -y -qq --no-install-recommends $$missing; \
	fi

$(BUILD)/%.o: %.c $(HEADERS)
	@mkdir -p $(dir $@)
	$(CC) $(CFLAGS) -c $< -o $@

$(BUILD)/libcolimpact.a: $(CORE_OBJ)
	ar rcs $@ $^

$(BUILD)/colimpact: $(BUILD)/server/main.o $(SERVER_OBJ) $(BUILD)/libcolimpact.a
	$(CC) $(CFLAGS) $^ $(APP_LIBS) $(LDFLAGS) -o $@

$(BUILD)/test_all: $(TEST_OBJ) $(SERVER_OBJ) $(BUILD)/libcolimpact.a
	$(CC) $(CFLAGS) $^ -lcriterion $(APP_LIBS) $(LDFLAGS) -o $@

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

$(BUILD)/chart: $(BUILD)/bench/chart.o $(BUILD)/bench/chart_svg.o $(BUILD)/bench/pareto.o \
                $(BUILD)/libcolimpact.a
	$(CC) $(CFLAGS) $^ $(LDLIBS) $(LDFLAGS) -o $@

$(BUILD)/failure_map: $(BUILD)/bench/failure_map.o $(BUILD)/libcolimpact.a
	$(CC) $(CFLAGS) $^ $(LDLIBS) $(LDFLAGS) -o $@

# Tests find the binary and the examples through these variables.  The
# Criterion suite, then the HTTP integration tests against the real server.
check: $(BUILD)/colimpact $(BUILD)/test_all
	COLIMPACT_BIN=$(BUILD)/colimpact COLIMPACT_TOP=$(CURDIR) $(BUILD)/test_all $(TEST_ARGS)
	COLIMPACT_BIN=$(CURDIR)/$(BUILD)/colimpact COLIMPACT_TOP=$(CURDIR) PYTHONDONTWRITEBYTECODE=1 \
	  $(PYTHON) -m pytest -q -p no:cacheprovider tests/integration

test: deps
	$(MAKE) all
	$(MAKE) check

sanitize: deps
	$(MAKE) BUILD=build-san OPT="-O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=all" \
	  LDFLAGS="-fsanitize=address,undefined" TEST_ARGS=--no-early-exit check

bench:
	$(MAKE) deps EXTRA_PKGS="$(BENCH_PKGS)"
	$(MAKE) all
	$(BUILD)/bench_solve
	$(BUILD)/bench_sweep
	$(BUILD)/bench_regions
	$(BUILD)/bench_fe
	$(BUILD)/bench_batch
	COLIMPACT_BIN=$(CURDIR)/$(BUILD)/colimpact PEER_BIN=$(CURDIR)/$(BUILD)/peer_gsl bash bench/bench_peer.sh
	$(BUILD)/bench_dtoa
	COLIMPACT_BIN=$(CURDIR)/$(BUILD)/colimpact SERVER_THREADS=2 bash bench/bench_http.sh
	COLIMPACT_BIN=$(CURDIR)/$(BUILD)/colimpact SERVER_THREADS=1 bash bench/bench_http.sh
	$(MAKE) chart

# Serves on 127.0.0.1:8080 with the cache colimpact.db in this directory.
run: deps
	$(MAKE) $(BUILD)/colimpact
	$(BUILD)/colimpact serve --bind 127.0.0.1 --port 8080 --db colimpact.db

# The README's region map.
docs: $(BUILD)/colimpact
	mkdir -p docs
	echo '{"e":0.01,"alpha":0,"N":1,"m_range":[0.01,1000],"v_range":[0.03,30],"format":"svg"}' | \
	  $(BUILD)/colimpact regions > docs/regions_fig10.svg

# The speed-accuracy chart and the failure map (a few minutes on 2 cores).
chart: $(BUILD)/chart $(BUILD)/failure_map
	mkdir -p docs
	$(BUILD)/chart docs
	$(BUILD)/failure_map docs

format:
	clang-format -i core/*.[ch] server/*.[ch] tests/*.[ch] bench/*.c

clean:
	rm -rf build build-san build-clang
