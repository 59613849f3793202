//! Which sensor of a recording is on the hand and which on the forearm.

use alloc::string::String;
use alloc::vec::Vec;
use core::fmt;
use jointlab_protocol::recording::{key, Metadata, Recording};
use jointlab_protocol::SensorId;

/// Where a sensor of the pair is worn.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Role {
    Hand,
    Forearm,
}

impl Role {
    /// The word the formats and the messages use: `hand`, `forearm`.
    pub fn as_str(self) -> &'static str {
        match self {
            Role::Hand => key::HAND,
            Role::Forearm => key::FOREARM,
        }
    }
}

impl fmt::Display for Role {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Which sensor is on the hand and which on the forearm.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Roles {
    pub hand: SensorId,
    pub forearm: SensorId,
}

/// Why a recording cannot feed a two-sensor method.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum InputError {
    /// Fewer than two sensors have data.
    TooFewSensors { found: Vec<SensorId> },
    /// More than two sensors and no roles given.
    AmbiguousRoles { found: Vec<SensorId> },
    /// A role names a sensor with no data in the recording.
    NoDataFor { role: Role, id: SensorId },
    /// Hand and forearm are the same sensor.
    SameSensor(SensorId),
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let list = |ids: &[SensorId]| {
            let mut s = String::new();
            for (k, id) in ids.iter().enumerate() {
                if k > 0 {
                    s.push_str(", ");
                }
                let _ = fmt::Write::write_fmt(&mut s, format_args!("{id}"));
            }
            s
        };
        match self {
            InputError::TooFewSensors { found } if found.is_empty() => write!(f, "no sensor data"),
            InputError::TooFewSensors { found } => write!(f, "two sensors are needed, found only {}", list(found)),
            InputError::AmbiguousRoles { found } => write!(
                f,
                "{} sensors ({}): say which is the hand and which the forearm (metadata hand=/forearm= or --hand/--forearm)",
                found.len(),
                list(found)
            ),
            InputError::NoDataFor { role, id } => write!(f, "the {role} sensor {id} has no data in this recording"),
            InputError::SameSensor(id) => write!(f, "hand and forearm are both sensor {id}"),
        }
    }
}

impl Roles {
    /// Explicit choices first, then the recording's `hand=`/`forearm=`
    /// metadata, then the contract's rule: with exactly two sensors, the
    /// lower id is the hand.
    pub fn resolve(
        recording: &Recording,
        hand: Option<SensorId>,
        forearm: Option<SensorId>,
    ) -> Result<Roles, InputError> {
        Self::resolve_among(recording.sensor_ids(), &recording.metadata, hand, forearm)
    }

    /// The same, from the recording's sensor ids (`found`, ascending) and
    /// its metadata.
    pub fn resolve_among(
        found: Vec<SensorId>,
        metadata: &Metadata,
        hand: Option<SensorId>,
        forearm: Option<SensorId>,
    ) -> Result<Roles, InputError> {
        let hand = hand.or(metadata.hand());
        let forearm = forearm.or(metadata.forearm());
        let other = |id: SensorId| found.iter().copied().find(|&x| x != id);
        let roles = match (hand, forearm) {
            (Some(hand), Some(forearm)) => Roles { hand, forearm },
            _ if found.len() < 2 => return Err(InputError::TooFewSensors { found }),
            (Some(hand), None) if found.len() == 2 => Roles {
                hand,
                forearm: other(hand).unwrap_or(hand),
            },
            (None, Some(forearm)) if found.len() == 2 => Roles {
                hand: other(forearm).unwrap_or(forearm),
                forearm,
            },
            (None, None) if found.len() == 2 => Roles {
                hand: found[0],
                forearm: found[1],
            },
            _ => return Err(InputError::AmbiguousRoles { found }),
        };
        if roles.hand == roles.forearm {
            return Err(InputError::SameSensor(roles.hand));
        }
        for (role, id) in roles.pairs() {
            if !found.contains(&id) {
                return Err(InputError::NoDataFor { role, id });
            }
        }
        Ok(roles)
    }

    /// Each role with its sensor, the hand first.
    pub fn pairs(&self) -> [(Role, SensorId); 2] {
        [(Role::Hand, self.hand), (Role::Forearm, self.forearm)]
    }

    /// The role of sensor `id` (`None`: not in the pair).
    pub fn role_of(&self, id: SensorId) -> Option<Role> {
        self.pairs()
            .into_iter()
            .find_map(|(role, of)| (of == id).then_some(role))
    }
}
