//! The usage text: every subcommand and option (docs/cli.md has the same with examples).

/// The whole usage text (`handseg --help`).
pub fn usage() -> String {
    format!(
        "usage: handseg <command> [args]\n\n\
         commands:\n  \
         info [--json] FILE…        frames, duration, sample rate, metadata and annotation\n  \
         segment FILE               segments (rests, grasps) and cuts (paper §4)\n  \
         evaluate FILE…             measures against the annotations beside the trials (paper §6.2)\n                             \
         (FILE: a GraspDB14 .txt trial, or a .mat, .csv or .tsv recording: see below)\n  \
         bench TRIAL.txt…           per-stage timings and peak heap on long trials made from these\n                             \
         [--frames 300,1000,10000,100000] [--search kd-tree,brute-force,band] [--max-full-frames N] [--repeat K]\n  \
         generate --out DIR [--subjects N] [--setup controlled|uncontrolled|both] [--seed S] [--demo]\n                             \
         synthetic GraspDB14 trials with _annot.txt (default: 10 people, both, seed 1;\n                             \
         --demo: the small subset the app loads on first start)\n  \
         synth-stats REAL_DIR GEN_DIR [--max N] [--trees N] [--realism-exclude A,B]\n                             \
         generated vs real trials side by side: ranges, steps, speeds, phases, sampling,\n                             \
         the realism test's AUC (--trees 0 skips it), and the paper §6.2 measures of the\n                             \
         speed baseline and the paper's method\n\n\
         segmentation options (segment, evaluate, bench, predict):\n{}\n\
         {}\n\
         clustering:\n{}\n\
         annotations and the parameter sweep:\n{}\n\
         baselines and peers (bench/):\n{}\n\
         data gloves and online segmentation:\n{}\n\
         robustness:\n{}",
        SEGMENTATION_OPTIONS,
        super::load::IMPORT_HELP.trim_start(),
        CLUSTER,
        ANNOTATIONS,
        PEERS,
        GLOVES,
        FUZZ
    )
}

/// Help for the segmentation options, shared by `segment` and `evaluate`.
pub const SEGMENTATION_OPTIONS: &str = "\
  --method paper|paper-nr|handseg|voegele|speed
                         preset for the open choices (default handseg), or a baseline:
                         voegele = Vögele et al. 2014, speed = fingertip speed threshold
  --radius R             search radius constant R in mm, r = R*sqrt(N) (default 4.25)
  --radius-adapt K       R = K x the trial's still spread in mm (handseg 0.8; 0 = R as given),
                         within --radius-adapt-min F and --radius-adapt-max F times R (0.9, 1.75);
                         --radius-adapt-quantile Q: the spread's quantile of frames (0.25)
  --ignoreband B         ignoreband in frames (default 4)
  --ignoreband-span K    a contour jump is taken over K frames (default 1: consecutive rows)
  --offsets -6,-1,0,1,6  time-stacking offsets in frames (default: paper, paper-nr -6,-1,0,1,6;
                         handseg -8,-1,0,1,8)
  --wrist full|fixed-root  hand-model wrist mode (default full)
  --json                 machine-readable output (1-based inclusive frames)
 further choices (default: the method's preset):
  --search band|kd-tree|brute-force (band: default, same result)   --reprojection on|off
  --reprojection-threshold F   --max-gap G   --monotone running-max|outer|inner
  --overlap-rule each|smaller   --merge-density F (0 = off)   --min-length FRAMES
  --border-candidates on|off   --refine FRAMES (0 = off)   --refine-radius F (times R*sqrt(15))
  --keep-agreed FRAMES (where reprojection refuses a pair, keep its common part this long; 0 = off)
  --short-agreed FRAMES (a shorter common part this long, kept where no segment is and as still as they are; 0 = off)
  --short-agreed-spread F (keep a short part only if its spread is at most F x the segments' median; 0 = any; 1)
  --gap-offsets LIST (a second, narrower stacking run in the gaps between segments, e.g. -4,-1,0,1,4; off)
  --gap-spread F (keep a gap segment only if its spread is at most F x the segments' median; 0 = any; 1)
  --still-merge MM_PER_S (merge touching segments where the hand's peak speed at the cut is below; 0 = off)
  --still-frame forearm|hand (the still merge's speed with or without the wrist's rotation)
  --still-window FRAMES (frames searched either side of the cut, 6)
 every length in frames is frames at 60 Hz, scaled to the trial's rate (docs/method.md §4)
 voegele (defaults are ours: docs/baselines.md):
  --voegele-growth square|triangle (2014 | 2017 variant)   --voegele-band FRAMES
  --voegele-stall FRAMES   --voegele-min-mass CELLS   --voegele-primitives on|off
 speed:
  --speed-threshold MM_PER_S (30)   --speed-smooth FRAMES (9)
  --speed-min-still FRAMES (8)   --speed-min-moving FRAMES (4)
";

/// Help for `cluster` and `bench-cluster`.
pub const CLUSTER: &str = "  cluster DIR…               trial clusters per person and Table 3's measures (paper §5, §6.3)
      --criterion area|path  segment similarity (default path)   --class object|grasp (default object)
      --segments computed|reference  pipeline segments (default) or the annotations' '.' segments
      --method paper|paper-nr|handseg  segmentation preset (default handseg)   --radius R (mm, segmentation)
      --cluster-radius R     radius constant of the cross-trial neighbours (mm)
      --setup all|controlled|uncontrolled  trials to read (default all)   --excerpt  one grasp per object and person
      --coverage F (0.66)  --min-path-nodes N (5)  --outside-cost F (1, units of r)
      --search blocks|kd-tree|brute-force  cross-trial neighbour search (same cells; default blocks)
      --lcs-threshold F (0.75)  --min-common N (2)  --json
  bench-cluster DIR…         time and peak memory of one set and of all sets, area against path
      [--repeat K] and the cluster options above (not --criterion, --json)
";

/// Help for the two commands.
pub const ANNOTATIONS: &str = "  sweep DIR [--json] [--radii 3.5,3.75,…] [--ignorebands 2,3,…] [segmentation options]
                             mean measures over DIR's annotated trials on R × B (default
                             R 3.5…5.5 step 0.25, B 2…6), reprojection off and on (paper Fig. 3)
  convert-annotation IN --to json|csv|eaf|graspdb14 [--from FORMAT] [--rate-hz 60] [--out FILE]
                             annotation sets between formats (input format from the extension)
";

/// Help for the three subcommands.
pub const PEERS: &str = "\
  features TRIAL.txt… (--json | --csv) [--stacked] [--offsets …] [--method M] [--wrist …]
                             the 15-D feature points (paper §4.1, mm, relative to the wrist)
                             or, with --stacked, the time-stacked vectors our methods search
                             (the method's offsets unless --offsets: handseg ±8, paper ±6);
                             --json: one object per trial per line; --csv: one trial
  predict TRIAL.txt… [--method M] [--set NAME] [--label NAME] [--repeat K] [--reference]
                             predictions in the shared JSON-lines format of bench/ (cuts,
                             first-call and warm seconds from the 15-D points, peak heap);
                             --reference: the annotations' cuts instead
  score PREDICTIONS.jsonl… [--json OUT.json] [--per-trial] [--markdown OUT.md]
                             the one scorer: paper §6.2 measures (both overlap readings),
                             covering, F1 at 5 frames and 1 %, Hausdorff, time, memory;
                             --per-trial: every trial's measures in the JSON too
";

/// Help for the glove commands.
pub const GLOVES: &str = "  simulate-glove TRIAL.txt --protocol P [--out FILE]   the bytes a glove would send for the trial
  decode-glove FILE --protocol P [--out TRIAL.txt] [--raw-out RAW.csv] [--rate-hz 60] [--chunk N] [--json]
                         decode a glove byte stream: counts of good, bad and dropped records,
                         discarded bytes; the GraspDB14 trial and the raw values
  bench-online TRIAL.txt… [--minutes 30] [--rate-hz 60] [--method M] [--hold-minutes H] [--json]
                         cost per incoming frame of the online segmentation over a long stream
                         made from the trials, with time per frame and memory per minute;
                         --hold-minutes: the stream starts with the hand still for H minutes
 glove options: --protocol cyber8|cyber8-22|cyber16|opengloves   --status (CyberGlove status byte)
   --multiplier M (CyberGlove III, 30*M Hz; default 2)   --analog-max N (OpenGloves; default 1023)
   --calibration CAL.json (default: the database-grid calibration of the protocol)
";

/// Help for the command.
pub const FUZZ: &str = "  fuzz [--iterations N] [--seed S] [--target NAME] [--corpus DIR] [--save DIR] [SEED_DIR…]
                             seeded mutation fuzzing of every parser (default 20000 inputs, seed 1,
                             corpus wasm/tests/fuzz-corpus): inputs per target, slowest input,
                             failures (saved into --save DIR/<target>/ to grow the corpus)
";
