# The campaign scripts' engines (sourced by scripts/scale-series and scripts/sesame-campaign): a
# pile is only ever continued by the engine that began it, known by its print and kept with the
# commit it was built from in WORK/engines/PRINT/{clumpkit,commit}.

# The engine's print: the first 16 hex digits of the SHA-256 of a short pile's final state (the
# study preset at scale 0.3 for 0.1 s: over 4,096 spheres, so the bodies are reordered by place as
# in a large pile; its fill struck at 0.05 s and the panels opened), on two threads (the engine
# gives the same bits on any thread count). About 15 s.
engine_print() {  # engine_print BINARY CLUMP SCRATCH (passive barriers: its two threads may share the cores with piles)
  rm -rf "$3" && mkdir -p "$3"
  printf '[simulation]\nmax_time = 0.1\n' > "$3/print.toml"
  OMP_WAIT_POLICY=PASSIVE "$1" pile "$2" --preset study --scale 0.3 --config "$3/print.toml" --threads 2 --no-frames -q -o "$3/pile" >/dev/null 2>&1
  sha256sum "$3/pile/final.vtp" | cut -c1-16
  rm -rf "$3"
}

# keep_engine BINARY COMMIT WORK CLUMP: files the binary under WORK/engines/PRINT/; prints PRINT.
# A binary of a print already kept replaces it when it is of a later commit: the same print gives
# the same piles, and the later commit may drive them better (the study's choice of piles).
keep_engine() {
  local p
  p=$(engine_print "$1" "$4" "$3/print")
  local kept
  kept=$(cat "$3/engines/$p/commit" 2>/dev/null || true)
  if [ ! -x "$3/engines/$p/clumpkit" ] || { [ -n "$kept" ] && [ "$kept" != "$2" ] && git merge-base --is-ancestor "$kept" "$2" 2>/dev/null; }; then
    mkdir -p "$3/engines/$p"
    install -m 755 "$1" "$3/engines/$p/clumpkit.new" && mv "$3/engines/$p/clumpkit.new" "$3/engines/$p/clumpkit"
    echo "$2" > "$3/engines/$p/commit"
  fi
  echo "$p"
}

# build_engine COMMIT PRINT WORK CLUMP: builds COMMIT's clumpkit in a worktree beside WORK and
# files it when its print is PRINT (minutes; saves the hours a pile has run).
build_engine() {
  (
    flock 9  # two piles of one commit build it once
    local src="$3/src-$1"
    [ -x "$3/engines/$2/clumpkit" ] && exit 0
    case "$1" in *-dirty|unknown|"") exit 1 ;; esac
    echo "$(date -u +%FT%TZ) building commit $1 for its engine (print $2) in $src" >&2
    [ -d "$src" ] || git worktree add -f "$src" "$1" >/dev/null 2>&1 || exit 1
    cmake -S "$src" -B "$src/build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null && cmake --build "$src/build" --target clumpkit >/dev/null || exit 1
    [ "$(keep_engine "$src/build/tools/clumpkit" "$1" "$3" "$4")" = "$2" ]
  ) 9>"$3/build.lock"
}

# print_clump BUILD WORK: the clump the print piles (the paper's 9-sphere layout), made once; prints its path.
print_clump() {
  local clump="$2/paper9.json"
  [ -f "$clump" ] || "$1/tools/clumpkit" import examples/paper9.csv --from csv --units mm --density 1019 -o "$clump" >/dev/null
  echo "$clump"
}

# tree_commit: this tree's commit, marked -dirty when tracked files differ from it (not buildable again).
tree_commit() {
  local commit
  commit=$(git rev-parse HEAD 2>/dev/null || true)
  [ -z "$(git status --porcelain --untracked-files=no 2>/dev/null)" ] || commit="$commit-dirty"
  echo "$commit"
}

# pack_checkpoint DIR KEPT: DIR's checkpoint.bin compressed into KEPT/checkpoint.bin.gz.
pack_checkpoint() { gzip -1c "$1/checkpoint.bin" > "$2/checkpoint.bin.gz"; }

# unpack_checkpoint KEPT DIR: KEPT/checkpoint.bin.gz back as DIR/checkpoint.bin, whole or not at all.
unpack_checkpoint() { gunzip -c "$1/checkpoint.bin.gz" > "$2/checkpoint.bin.part" && mv "$2/checkpoint.bin.part" "$2/checkpoint.bin"; }

# keep_piles SRC DATA WORK: every pile folder under SRC (one level down: N09/pile1, design/run03)
# copied to DATA, each replaced whole: a finished pile's result.json, pile.toml and profile.svg;
# an unfinished one's checkpoint (compressed), state.json, pile.toml and fingerprint with the
# engine print and commit of WORK (its engine) in DATA/.../resume. Prints what it kept.
keep_piles() {
  local src=$1 data=$2 work=$3 dir rel dest kept=0 resumed=0
  for dir in "$src"/*/*/; do
    dir=${dir%/}
    [ -f "$dir/pile.toml" ] || continue
    rel=${dir#"$src"/}
    dest="$data/$rel"
    rm -rf "$dest.new"
    if [ -f "$dir/result.json" ]; then
      mkdir -p "$dest.new"
      cp "$dir/result.json" "$dir/pile.toml" "$dest.new/"
      [ ! -f "$dir/profile.svg" ] || cp "$dir/profile.svg" "$dest.new/"
      kept=$((kept + 1))
    elif [ -f "$dir/checkpoint.bin" ] && [ -f "$dir/state.json" ] && [ -f "$work/engine-print" ]; then
      mkdir -p "$dest.new/resume"
      pack_checkpoint "$dir" "$dest.new/resume"
      cp "$dir/state.json" "$dir/pile.toml" "$dir/fingerprint.txt" "$dest.new/resume/"
      cp "$work/engine-print" "$work/engine-commit" "$dest.new/resume/"
      resumed=$((resumed + 1))
    else
      continue
    fi
    rm -rf "$dest" && mv "$dest.new" "$dest"
  done
  echo "$kept finished piles, $resumed under way"
}

# restore_piles DATA SRC WORK: keep_piles backwards, into a work folder that has no piles yet
# (an unfinished pile's engine print and commit go to WORK, for the engine that goes on with it).
restore_piles() {
  local data=$1 src=$2 work=$3 dir dest
  for dir in "$data"/*/*/; do
    dir=${dir%/}
    [ -f "$dir/result.json" ] || [ -f "$dir/resume/checkpoint.bin.gz" ] || continue
    dest="$src/${dir#"$data"/}"
    mkdir -p "$dest"
    if [ -f "$dir/result.json" ]; then
      cp "$dir/result.json" "$dir/pile.toml" "$dest/"
      [ ! -f "$dir/profile.svg" ] || cp "$dir/profile.svg" "$dest/"
    else
      unpack_checkpoint "$dir/resume" "$dest"
      cp "$dir/resume/state.json" "$dir/resume/pile.toml" "$dir/resume/fingerprint.txt" "$dest/"
      cp "$dir/resume/engine-print" "$work/engine-print" && cp "$dir/resume/engine-commit" "$work/engine-commit"
    fi
    echo "$(date -u +%FT%TZ) restored ${dir#"$data"/} from $dir"
  done
}

# campaign_engine BUILD WORK CLUMP SRC: the engine the campaign in SRC runs on (its unfinished
# piles' own, built from their commit when this machine lacks it, else this tree's; when neither,
# the unfinished piles start afresh, said); writes WORK/engine-print and engine-commit, prints the print.
campaign_engine() {
  local build=$1 work=$2 clump=$3 src=$4 print own unfinished=0 dir
  print=$(keep_engine "$build/tools/clumpkit" "$(tree_commit)" "$work" "$clump")
  for dir in "$src"/*/*/; do [ -f "$dir/checkpoint.bin" ] && [ ! -f "$dir/result.json" ] && unfinished=1; done
  own=$(cat "$work/engine-print" 2>/dev/null || true)
  if [ "$unfinished" = 1 ] && [ -n "$own" ] && [ "$own" != "$print" ]; then
    if [ -x "$work/engines/$own/clumpkit" ] || build_engine "$(cat "$work/engine-commit" 2>/dev/null || true)" "$own" "$work" "$clump"; then
      print=$own
    else
      echo "$(date -u +%FT%TZ) the unfinished piles were begun by an engine this machine does not have and could not build" \
           "(print $own, commit $(cat "$work/engine-commit" 2>/dev/null || echo unknown); this tree's print $print): they start afresh" >&2
      for dir in "$src"/*/*/; do [ -f "$dir/result.json" ] || rm -f "$dir/checkpoint.bin" "$dir/state.json"; done
    fi
  fi
  echo "$print" > "$work/engine-print" && cp "$work/engines/$print/commit" "$work/engine-commit"
  echo "$print"
}
