//! GraspDB14 file names and what they say (docs/formats.md, "GraspDB14 file names"): set-up,
//! object, Feix grasp, single action and hand, subject and trial number, and the name of a
//! trial's annotation sidecar.
use super::RecordingStart;
use serde::Serialize;

/// Object names by GraspDB14 object id 1…16 (docs/method.md §1; index = id − 1).
pub const OBJECT_NAMES: [&str; 16] = [
    "ball",
    "pen",
    "bottle",
    "mug",
    "glass",
    "bowl",
    "cube",
    "business card",
    "oval jar",
    "bottle crate",
    "classic notebook",
    "small cylinder",
    "large cylinder",
    "carton lying",
    "carton standing",
    "bottle cap",
];

/// Grasp names of the Feix et al. GRASP taxonomy, ids 1…33 (index = id − 1). The 25 used
/// in controlled transport are listed in paper Table 1 (which prints grasp 4 as
/// "abducted thumb"; the taxonomy's name is "adducted thumb").
pub const FEIX_GRASP_NAMES: [&str; 33] = [
    "large diameter",
    "small diameter",
    "medium wrap",
    "adducted thumb",
    "light tool",
    "prismatic 4 finger",
    "prismatic 3 finger",
    "prismatic 2 finger",
    "palmar pinch",
    "power disk",
    "power sphere",
    "precision disk",
    "precision sphere",
    "tripod",
    "fixed hook",
    "lateral",
    "index finger extension",
    "extension type",
    "distal type",
    "writing tripod",
    "tripod variation",
    "parallel extension",
    "adduction grip",
    "tip pinch",
    "lateral tripod",
    "sphere 4 finger",
    "quadpod",
    "sphere 3 finger",
    "stick",
    "palmar",
    "ring",
    "ventral",
    "inferior pincer",
];

/// Recording set-up of a GraspDB14 trial (paper §3), from the file name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub enum Setup {
    /// `ex01`: uncontrolled transport of an object.
    Uncontrolled,
    /// `ex02`: single actions (open, interaction, close, close tightly) with one hand.
    SingleAction,
    /// `ex03`: controlled transport with a prescribed Feix grasp.
    Controlled,
    /// `calib`: the subject's calibration stream.
    Calibration,
    /// The name follows none of the database's patterns.
    #[default]
    Unknown,
}

/// The single action of an `ex02` trial (letter after the object id).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Ex02Action {
    /// `o`: open.
    Open,
    /// `i`: interaction.
    Interaction,
    /// `s`: close.
    Close,
    /// `f`: close tightly.
    CloseTightly,
}

/// The acting hand of an `ex02` trial.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum Hand {
    /// `l`
    Left,
    /// `r`
    Right,
}

/// Trial metadata: parsed from the file name ([`parse_file_name`]), plus the recording
/// start from the first row when read by [`super::parse_trial`].
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct TrialMeta {
    /// Recording set-up (`ex01`, `ex02`, `ex03`, `calib`).
    pub setup: Setup,
    /// GraspDB14 object id (1…16); `None` when absent or 0 ("no object").
    pub object_id: Option<u32>,
    /// Object name for `object_id` ([`OBJECT_NAMES`]); `None` for unknown ids.
    pub object_name: Option<String>,
    /// Feix taxonomy grasp id (`ex03` only).
    pub grasp_id: Option<u32>,
    /// Feix grasp name ([`FEIX_GRASP_NAMES`]).
    pub grasp_name: Option<String>,
    /// Subject number from `suNN`.
    pub subject: Option<u32>,
    /// Trial number (the number after `rad`/`raw`).
    pub trial: Option<u32>,
    /// `ex02` action.
    pub action: Option<Ex02Action>,
    /// `ex02` acting hand.
    pub hand: Option<Hand>,
    /// Date and time of the first frame; `None` for metadata from a name alone.
    pub recorded_at: Option<RecordingStart>,
}

/// The annotation sidecar's name for a trial file: `<stem>_annot.txt` beside it.
pub fn annotation_file_name(trial_name: &str) -> String {
    let stem = trial_name.strip_suffix(".txt").unwrap_or(trial_name);
    format!("{stem}_annot.txt")
}

/// Metadata from a GraspDB14 file name (directories and a leading `r_` are ignored):
/// `<obj>_ex01-rad-<trial>-grasp-su<NN>`, `<obj>_<feix>_ex03-rad-<trial>-grasp-su<NN>`,
/// `<obj>_<o|i|s|f>_<l|r>_ex02-rad-<trial>-grasp-su<NN>`, `00_calib-rad-su<NN>`.
/// Names that fit none of these give [`Setup::Unknown`] with the fields left `None`.
pub fn parse_file_name(name: &str) -> TrialMeta {
    let base = name
        .rsplit(['/', '\\'])
        .next()
        .unwrap_or(name)
        .to_ascii_lowercase();
    let base = base.strip_suffix(".txt").unwrap_or(&base);
    let base = base.strip_suffix("_annot").unwrap_or(base);
    let base = base.strip_prefix("r_").unwrap_or(base);
    let mut meta = TrialMeta::default();

    // Prefix fields separated by '_' up to the set-up token (exNN… or calib…).
    let parts: Vec<&str> = base.split('_').collect();
    let Some(setup_at) = parts
        .iter()
        .position(|p| p.starts_with("ex") || p.starts_with("calib"))
    else {
        return meta;
    };
    let prefix = &parts[..setup_at];
    let rest = parts[setup_at..].join("_");
    let pieces: Vec<&str> = rest.split('-').collect();
    let setup_token = pieces.first().copied().unwrap_or("");
    let setup = match setup_token {
        "ex01" => Setup::Uncontrolled,
        "ex02" => Setup::SingleAction,
        "ex03" => Setup::Controlled,
        "calib" => Setup::Calibration,
        _ => return meta,
    };
    let number = |s: &str| -> Option<u32> {
        if !s.is_empty() && s.bytes().all(|b| b.is_ascii_digit()) {
            s.parse().ok()
        } else {
            None
        }
    };
    // Prefix: object id, then the set-up's own fields.
    let expected_prefix = match setup {
        Setup::Uncontrolled => 1,
        Setup::Controlled => 2,
        Setup::SingleAction => 3,
        _ => 1,
    };
    if prefix.len() != expected_prefix || number(prefix[0]).is_none() {
        return meta;
    }
    meta.setup = setup;
    meta.object_id = number(prefix[0]).filter(|&id| id != 0);
    match setup {
        Setup::Controlled => meta.grasp_id = number(prefix[1]),
        Setup::SingleAction => {
            meta.action = match prefix[1] {
                "o" => Some(Ex02Action::Open),
                "i" => Some(Ex02Action::Interaction),
                "s" => Some(Ex02Action::Close),
                "f" => Some(Ex02Action::CloseTightly),
                _ => None,
            };
            meta.hand = match prefix[2] {
                "l" => Some(Hand::Left),
                "r" => Some(Hand::Right),
                _ => None,
            };
        }
        _ => {}
    }
    // The database's tools: Feix grasp 14 (tripod) is always on the bottle cap (object 16).
    if meta.grasp_id == Some(14) {
        meta.object_id = Some(16);
    }
    // Suffix pieces: [variant] rad|raw <trial> grasp|rest su<NN>.
    if let Some(unit_at) = pieces.iter().position(|p| *p == "rad" || *p == "raw") {
        meta.trial = pieces.get(unit_at + 1).and_then(|p| number(p));
    }
    meta.subject = pieces
        .iter()
        .find_map(|p| p.strip_prefix("su").and_then(number));
    meta.object_name = meta
        .object_id
        .and_then(|id| OBJECT_NAMES.get((id as usize).wrapping_sub(1)))
        .map(|s| s.to_string());
    meta.grasp_name = meta
        .grasp_id
        .and_then(|id| FEIX_GRASP_NAMES.get((id as usize).wrapping_sub(1)))
        .map(|s| s.to_string());
    meta
}
