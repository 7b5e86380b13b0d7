//! MIT motor-driver protocol, SocketCAN transport and simulated drivers.
