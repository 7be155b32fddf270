//! The glove options shared by `simulate-glove` and `decode-glove`: the protocol and the
//! calibration (docs/gloves.md).
use super::args::Args;
use super::help::GLOVES;
use super::load::read_text;
use handseg::glove::Protocol;
use handseg::glove::calibration::Calibration;

pub const GLOVE_OPTIONS: [&str; 4] = ["protocol", "multiplier", "analog-max", "calibration"];

pub fn protocol(args: &Args) -> Result<Protocol, String> {
    let name = args.options.get("protocol").ok_or_else(|| format!("--protocol is required\n{GLOVES}"))?;
    let mut p = Protocol::parse(name).ok_or_else(|| format!("--protocol: '{name}' is not cyber8, cyber8-22, cyber16 or opengloves"))?;
    let number = |key: &str| -> Result<Option<u16>, String> {
        args.options.get(key).map(|v| v.parse::<u16>().map_err(|_| format!("--{key}: '{v}' is not a whole number"))).transpose()
    };
    match &mut p {
        Protocol::Cyber8 { status_byte, .. } => *status_byte = args.flag("status"),
        _ if args.flag("status") => return Err("--status applies to the CyberGlove 8-bit stream only".into()),
        _ => {}
    }
    if let Some(m) = number("multiplier")? {
        match &mut p {
            Protocol::Cyber16 { multiplier } => *multiplier = u8::try_from(m).unwrap_or(0),
            _ => return Err("--multiplier applies to cyber16 only".into()),
        }
    }
    if let Some(m) = number("analog-max")? {
        match &mut p {
            Protocol::OpenGloves { analog_max } => *analog_max = m,
            _ => return Err("--analog-max applies to opengloves only".into()),
        }
    }
    p.check().map_err(|e| e.to_string())?;
    Ok(p)
}

pub fn calibration(args: &Args, protocol: Protocol) -> Result<Calibration, String> {
    match args.options.get("calibration") {
        None => Ok(Calibration::default_for(protocol)),
        Some(path) => {
            let cal = read_text(path).and_then(|t| Calibration::from_json(path, &t)).map_err(|e| e.to_string())?;
            if cal.protocol != protocol {
                return Err(format!("{path}: the calibration is for {:?}, not {protocol:?}", cal.protocol));
            }
            Ok(cal)
        }
    }
}

pub fn with(extra: &[&'static str]) -> Vec<&'static str> {
    GLOVE_OPTIONS.iter().chain(extra).copied().collect()
}
