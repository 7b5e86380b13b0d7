//! MIT motor-driver protocol, SocketCAN transport and simulated drivers.
//!
//! * [`protocol`]: the frames of Ben Katz's MIT motor-controller firmware
//!   (Mini Cheetah actuators, CubeMars AK motors in MIT mode), pure code;
//! * [`bus`]: the [`bus::Bus`] trait, over SocketCAN or in-process;
//! * [`sim`]: simulated drivers that answer as the firmware does;
//! * [`config`]: the bus map, `models/can.toml`;
//! * [`vcan`]: finding (or creating) a virtual CAN interface for tests.

pub mod bus;
pub mod config;
pub mod error;
pub mod frame;
pub mod protocol;
pub mod sim;
pub mod vcan;

pub use bus::{Bus, MemoryBus, MemoryHub, SocketCanBus};
pub use config::{BusMap, JointConfig, JointState};
pub use error::{BusError, ConfigError, DecodeError, FrameError, RangeError};
pub use frame::Frame;
pub use protocol::{Command, MotorRanges, Reply, Special};
