# telenano — the two commands of the README, and a few helpers.
#   make run    install missing Debian packages, build, start the main job
#   make test   install missing Debian packages, build, run the whole test suite
# Both are idempotent: packages are installed only when missing and the build
# is incremental.

BUILD   ?= build
JOBS    ?= $(shell nproc 2>/dev/null || echo 2)
CMAKE_BUILD_TYPE ?= RelWithDebInfo
SUDO    := $(shell [ "$$(id -u)" -eq 0 ] || echo sudo)

# Debian 12 packages needed to build, test and run (README.md).
PACKAGES := build-essential cmake pkg-config git \
  libeigen3-dev libgtest-dev libgmock-dev libbenchmark-dev \
  libosmesa6-dev libegl-dev libgl-dev libglfw3-dev libimgui-dev libstb-dev python3-glad \
  libopencv-dev libassimp-dev libcomedi-dev fonts-dejavu-core \
  libpng-dev libtiff-dev \
  xvfb xauth gwyddion libsqlite3-dev time
# Extra packages for `make docs-images` only (the plots of docs/physics.md,
# the component graph of docs/architecture.md).
DOCS_PACKAGES := python3-matplotlib graphviz
# Extra packages for `make fuzz` only.
FUZZ_PACKAGES := clang-14 libclang-rt-14-dev

.PHONY: all deps build run test demo fuzz bench clean docs-images

all: build

# Install only what dpkg says is missing; no network is touched otherwise.
define install_missing
	@missing=""; for p in $(1); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q 'install ok installed' || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  echo "telenano: installing Debian packages:$$missing"; \
	  $(SUDO) apt-get update -q && \
	  $(SUDO) env DEBIAN_FRONTEND=noninteractive apt-get install -y -q $$missing; \
	fi
endef

deps:
	$(call install_missing,$(PACKAGES))

$(BUILD)/CMakeCache.txt:
	cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=$(CMAKE_BUILD_TYPE)

build: deps $(BUILD)/CMakeCache.txt
	cmake --build $(BUILD) -j $(JOBS)

# The main job: the desktop app when there is a display, the headless demo
# otherwise (`telenano` alone would only say that there is no display).
run: build
	@if [ -n "$$DISPLAY$$WAYLAND_DISPLAY" ]; then \
	  ./$(BUILD)/bin/telenano gui; \
	else \
	  echo "telenano: no display, so the headless demo (telenano demo); with a display make run opens the desktop app"; \
	  ./$(BUILD)/bin/telenano demo; \
	fi

test: build
	cd $(BUILD) && ctest --output-on-failure -j $(JOBS)

bench: build
	./$(BUILD)/bin/telenano bench

fuzz: deps
	$(call install_missing,$(FUZZ_PACKAGES))
	cmake -S . -B $(BUILD)-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DTELENANO_FUZZ=ON \
	  -DCMAKE_C_COMPILER=clang-14 -DCMAKE_CXX_COMPILER=clang++-14 -DBUILD_TESTING=OFF -DTELENANO_BENCH=OFF
	cmake --build $(BUILD)-fuzz -j $(JOBS) --target fuzz_all
	./tests/fuzz/run-smoke.sh $(BUILD)-fuzz

# Re-draw the pictures of docs/ (docs/images) from the telenano commands and
# the build's component table.
docs-images: build
	$(call install_missing,$(DOCS_PACKAGES))
	/usr/bin/python3 docs/scripts/plot_forces_contact.py ./$(BUILD)/bin/telenano
	sh docs/scripts/haptics_images.sh ./$(BUILD)/bin/telenano
	/usr/bin/python3 docs/scripts/plot_dynamics.py ./$(BUILD)/bin/telenano
	sh docs/scripts/visulator_images.sh ./$(BUILD)/bin/telenano
	sh docs/scripts/user_guide_images.sh ./$(BUILD)/bin/telenano
	sh docs/scripts/sample_images.sh ./$(BUILD)/bin/telenano
	sh docs/scripts/push_images.sh ./$(BUILD)/bin/telenano
	sh docs/scripts/training_images.sh ./$(BUILD)/bin/telenano
	sh docs/scripts/architecture_diagram.sh $(BUILD)/components.txt docs/images/architecture.png
	sh docs/scripts/pushing_images.sh ./$(BUILD)/bin/telenano

clean:
	rm -rf $(BUILD) $(BUILD)-fuzz
