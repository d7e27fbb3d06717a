# The sample workflow: the paper's four examples and a badly parametrized surface, end to end.
#
#   sg-sample -> sg-import -> sg-tfi -> sg-smooth -> sg-quality -> sg-export
#   sg-sample cloud -> sg-fit -> sg-tfi -> sg-smooth -> sg-quality
#
# Every step is a rule with its real prerequisites (the tool binaries included), so `make -j`
# runs faces in parallel and a second `make` does nothing. `make real` runs the same chain over
# the griddable faces of two real CAD models from ../../shared/cad. `make model` grids whole
# models as one watertight multi-block grid each (model.mk). Outputs go to $(OUT)/.
#
# Settings follow the paper's figures (Khamayseh & Mastin 1996, §4):
#   singular, rocket   zero control functions, orthogonal (Neumann) boundaries      (Figs. 2, 3)
#   concave-convex     boundary control functions, Dirichlet orthogonality          (Fig. 4)
#   periodic           zero control functions, periodic seam as a branch cut       (Fig. 5)
#   badly-parametrized zero control functions, Dirichlet boundaries (the main argument)

BIN    ?= ../build/bin
OUT    ?= out
SHARED ?= ../../shared
SIZE   ?= 61x41
# First-cell spacing (mm) for Dirichlet orthogonality on concave-convex.
SPACING ?= 1.0

SMOOTH_singular           = --control none --bc all=orthogonal
SMOOTH_rocket             = --control none --bc all=orthogonal
SMOOTH_concave-convex     = --control boundary --bc all=dirichlet-orthogonal:$(SPACING)
SMOOTH_periodic           = --control none
SMOOTH_badly-parametrized = --control none --bc all=dirichlet
SMOOTH_cloud              = --control none --bc all=orthogonal

# sample-patch pairs: rocket has three faces (nose, body, skirt).
GRIDS = singular-1 rocket-1 rocket-2 rocket-3 concave-convex-1 periodic-1 badly-parametrized-1 \
        cloud-1

TFI  = $(GRIDS:%=$(OUT)/%.tfi.sgrid)
ELL  = $(GRIDS:%=$(OUT)/%.ell.sgrid)
VTS  = $(GRIDS:%=$(OUT)/%.ell.vts)

.PHONY: all real model clean
.DELETE_ON_ERROR:
.SECONDARY:

all: $(OUT)/report.html $(OUT)/samples.cgns $(VTS)
	@cat $(OUT)/summary.txt
	@echo "report: $(abspath $(OUT)/report.html)"

$(OUT):
	mkdir -p $@

$(OUT)/%.step: $(BIN)/sg-sample | $(OUT)
	$(BIN)/sg-sample $* -o $@

$(OUT)/%.nurbs.json: $(OUT)/%.step $(BIN)/sg-import
	$(BIN)/sg-import $< -o $@

$(OUT)/cloud.xyz: $(BIN)/sg-sample | $(OUT)
	$(BIN)/sg-sample cloud concave-convex --count 4000 --noise 0.05 -o $@

$(OUT)/cloud.nurbs.json: $(OUT)/cloud.xyz $(BIN)/sg-fit
	$(BIN)/sg-fit $< --ctrl 16x16 --iterations 3 -o $@

# One TFI and one elliptic rule per sample-patch pair: $(1) sample, $(2) patch id.
define grid_rules
$(OUT)/$(1)-$(2).tfi.sgrid: $(OUT)/$(1).nurbs.json $(BIN)/sg-tfi
	$(BIN)/sg-tfi $$< --patch $(2) --size $(SIZE) -o $$@
$(OUT)/$(1)-$(2).ell.sgrid: $(OUT)/$(1).nurbs.json $(OUT)/$(1)-$(2).tfi.sgrid $(BIN)/sg-smooth
	$(BIN)/sg-smooth $(OUT)/$(1).nurbs.json $(OUT)/$(1)-$(2).tfi.sgrid $(SMOOTH_$(1)) -o $$@
endef
$(eval $(call grid_rules,singular,1))
$(eval $(call grid_rules,rocket,1))
$(eval $(call grid_rules,rocket,2))
$(eval $(call grid_rules,rocket,3))
$(eval $(call grid_rules,concave-convex,1))
$(eval $(call grid_rules,periodic,1))
$(eval $(call grid_rules,badly-parametrized,1))
$(eval $(call grid_rules,cloud,1))

$(OUT)/%.ell.vts: $(OUT)/%.ell.sgrid $(BIN)/sg-export
	$(BIN)/sg-export $< --format vts --quality -o $@

$(OUT)/samples.cgns: $(ELL) $(BIN)/sg-export
	$(BIN)/sg-export $(ELL) --format cgns --quality -o $@

# One report compares the TFI and elliptic grid of every sample; elliptic grids must not fold.
$(OUT)/report.html: $(TFI) $(ELL) $(BIN)/sg-quality
	$(BIN)/sg-quality $(foreach g,$(GRIDS),$(OUT)/$(g).tfi.sgrid $(OUT)/$(g).ell.sgrid) \
	  --html $@ --json $(OUT)/quality.json --summary > $(OUT)/summary.txt
	$(BIN)/sg-quality $(ELL) --require 'count_folded==0' > /dev/null

# Real CAD: every four-sided, degenerate or periodic face of two models, gridded and smoothed.
REAL_MODELS = exhaust k1_alias_nurbs
real: $(REAL_MODELS:%=$(OUT)/real/%.done)

$(OUT)/real/%.nurbs.json: $(SHARED)/cad/%.stp $(BIN)/sg-import
	mkdir -p $(dir $@)
	$(BIN)/sg-import $< -o $@

$(OUT)/real/%.done: $(OUT)/real/%.nurbs.json $(BIN)/sg-tfi $(BIN)/sg-smooth $(BIN)/sg-quality
	rm -rf $(OUT)/real/$* && mkdir -p $(OUT)/real/$*
	$(BIN)/sg-tfi $< --all --size $(SIZE) -o $(OUT)/real/$*
	for g in $(OUT)/real/$*/patch-*.sgrid; do \
	  $(BIN)/sg-smooth $< $$g --control none -o $${g%.sgrid}.ell.sgrid \
	    || echo "$*: smoothing $$g failed (exit $$?)"; \
	done
	$(BIN)/sg-quality $(OUT)/real/$*/*.ell.sgrid --summary > $(OUT)/real/$*.summary.txt
	cat $(OUT)/real/$*.summary.txt
	touch $@

# Whole models as one watertight multi-block grid each (model.mk): the sample rocket (its nose,
# body and skirt sewn into one model), exhaust.stp and cone_sphere_catia.stp from ../../shared/cad.
model: $(OUT)/rocket.step
	$(MAKE) -f model.mk MODEL=rocket STEP=$(OUT)/rocket.step SPACING=4 FLOATING=1 BIN=$(BIN) \
	  OUT=$(OUT)
	$(MAKE) -f model.mk MODEL=exhaust STEP=$(SHARED)/cad/exhaust.stp SPACING=8 BIN=$(BIN) \
	  OUT=$(OUT)
	$(MAKE) -f model.mk MODEL=cone_sphere_catia STEP=$(SHARED)/cad/cone_sphere_catia.stp \
	  SPACING=10 BIN=$(BIN) OUT=$(OUT)

clean:
	rm -rf $(OUT)
