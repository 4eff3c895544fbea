//! The live view: the channels of a recording (`/scan`, `/tf`, `/legs`, `/legs/track`, `/gait`,
//! `/diagnostics`, `/gait/parameters`, same schemas, same JSON, from [`record::Encoder`]) published on a Foxglove
//! WebSocket server (the `foxglove` SDK's), so Foxglove or Lichtblick can watch a walk as it
//! happens. It listens on loopback (`127.0.0.1:8765`) unless told otherwise.
//!
//! Messages are only encoded while a client is subscribed to their channel, so an unwatched view
//! costs the per-scan loop almost nothing.
//!
//! ```no_run
//! let mut view = live::LiveView::start("127.0.0.1:8765", geom::Mounting::default())?;
//! view.sensor(&scip::Model::Ubg04lxF01.parameters());
//! // In the scan loop: view.scan(&scan); view.prediction(&prediction);
//! # Ok::<(), live::LiveError>(())
//! ```
#![deny(missing_docs)]

use foxglove::{ChannelBuilder, Context, PartialMetadata, RawChannel, Schema, WebSocketServer};
use geom::{Mounting, ScanGeometry};
use record::channels::{MESSAGE_ENCODING, SCHEMA_ENCODING};
use record::{Diagnostics, Encoder, GaitParameters, Prediction, Topic};
use std::collections::BTreeMap;
use std::sync::Arc;
use std::time::{Duration, Instant};
use thiserror::Error;

/// Default address of the live view: loopback only.
pub const DEFAULT_ADDR: &str = "127.0.0.1:8765";

/// Why the live view could not start.
#[derive(Debug, Error)]
pub enum LiveError {
    /// The address is not `HOST:PORT`.
    #[error("live view address {0:?}: expected HOST:PORT, e.g. 127.0.0.1:8765")]
    Address(String),
    /// The server or a channel could not be set up (e.g. the port is taken).
    #[error("live view on {addr}: {reason}")]
    Server {
        /// The address.
        addr: String,
        /// What the SDK said.
        reason: String,
    },
}

/// A running live view. Dropping it stops the server.
pub struct LiveView {
    server: Option<foxglove::WebSocketServerHandle>,
    /// The channels and the server belong to this context; it lives as long as the view.
    _context: Arc<Context>,
    channels: BTreeMap<Topic, Arc<RawChannel>>,
    encoder: Encoder,
    geometry: Option<ScanGeometry>,
    mounting: Mounting,
    last_transform: Option<Instant>,
    port: u16,
}

impl LiveView {
    /// Starts the server on `addr` (`HOST:PORT`; port 0 picks a free one) with every channel.
    pub fn start(addr: &str, mounting: Mounting) -> Result<LiveView, LiveError> {
        let (host, port) = addr
            .rsplit_once(':')
            .and_then(|(h, p)| Some((h.trim_matches(['[', ']']), p.parse::<u16>().ok()?)))
            .filter(|(h, _)| !h.is_empty())
            .ok_or_else(|| LiveError::Address(addr.to_string()))?;
        let failed = |e: foxglove::FoxgloveError| LiveError::Server {
            addr: addr.to_string(),
            reason: e.to_string(),
        };
        let context = Context::new();
        let mut channels = BTreeMap::new();
        for topic in Topic::ALL {
            let schema = Schema::new(
                topic.schema_name(),
                SCHEMA_ENCODING,
                topic.schema().as_bytes().to_vec(),
            );
            let channel = ChannelBuilder::new(topic.name())
                .context(&context)
                .message_encoding(MESSAGE_ENCODING)
                .schema(schema)
                .build_raw()
                .map_err(failed)?;
            channels.insert(topic, channel);
        }
        let server = WebSocketServer::new()
            .name(concat!("ltgad ", env!("CARGO_PKG_VERSION")))
            .bind(host, port)
            .context(&context)
            .start_blocking()
            .map_err(failed)?;
        let port = server.port();
        Ok(LiveView {
            server: Some(server),
            _context: context,
            channels,
            encoder: Encoder::new(),
            geometry: None,
            mounting,
            last_transform: None,
            port,
        })
    }

    /// The port the server listens on.
    pub fn port(&self) -> u16 {
        self.port
    }

    /// The sensor's parameters (after every connect): the layout of the scans that follow.
    pub fn sensor(&mut self, parameters: &scip::Parameters) {
        self.geometry = Some(ScanGeometry::from(parameters));
    }

    fn watched(&self, topic: Topic) -> Option<&Arc<RawChannel>> {
        self.channels.get(&topic).filter(|c| c.has_sinks())
    }

    /// Publishes a scan (and, once a second, the transform).
    pub fn scan(&mut self, scan: &scip::Scan) {
        let log = PartialMetadata::with_log_time(scan.host_time_ns);
        let due = self
            .last_transform
            .is_none_or(|t| t.elapsed() >= Duration::from_secs(1));
        if due {
            if let Some(channel) = self.channels.get(&Topic::Transform) {
                channel.log_with_meta(self.encoder.transform(&self.mounting), log);
                self.last_transform = Some(Instant::now());
            }
        }
        let (Some(geometry), Some(channel)) = (self.geometry, self.watched(Topic::Scan)) else {
            return;
        };
        let channel = channel.clone();
        let data = self.encoder.scan(&geometry, &scan.into());
        channel.log_with_meta(data, log);
    }

    /// Publishes a prediction on `/legs`, `/legs/track` and `/gait`.
    pub fn prediction(&mut self, p: &Prediction) {
        let log = PartialMetadata::with_log_time(p.host_time_ns);
        if let Some(c) = self.watched(Topic::Legs).cloned() {
            c.log_with_meta(self.encoder.scene(p), log);
        }
        if let Some(c) = self.watched(Topic::Track).cloned() {
            c.log_with_meta(self.encoder.track(p), log);
        }
        if let Some(c) = self.watched(Topic::Gait).cloned() {
            c.log_with_meta(self.encoder.gait(p), log);
        }
    }

    /// Publishes a stride's gait parameters on `/gait/parameters`.
    pub fn gait_parameters(&mut self, g: &GaitParameters) {
        if let Some(c) = self.watched(Topic::GaitParameters).cloned() {
            c.log_with_meta(
                self.encoder.gait_parameters(g),
                PartialMetadata::with_log_time(g.host_time_ns),
            );
        }
    }

    /// Publishes the simulated walker's truth of a scan on `/truth`.
    pub fn truth(&mut self, t: &record::Truth) {
        if let Some(c) = self.watched(Topic::Truth).cloned() {
            c.log_with_meta(
                self.encoder.truth(t),
                PartialMetadata::with_log_time(t.host_time_ns),
            );
        }
    }

    /// Publishes a `/diagnostics` message.
    pub fn diagnostics(&mut self, d: &Diagnostics) {
        if let Some(c) = self.watched(Topic::Diagnostics).cloned() {
            c.log_with_meta(
                self.encoder.diagnostics(d),
                PartialMetadata::with_log_time(d.host_time_ns),
            );
        }
    }
}

impl Drop for LiveView {
    fn drop(&mut self) {
        if let Some(server) = self.server.take() {
            drop(server.stop());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn addresses_are_checked_and_loopback_is_the_default() {
        assert!(DEFAULT_ADDR.starts_with("127.0.0.1:"));
        for bad in [
            "8765",
            "localhost",
            ":8765",
            "127.0.0.1:port",
            "127.0.0.1:70000",
        ] {
            let err = LiveView::start(bad, Mounting::default()).err().unwrap();
            assert!(matches!(err, LiveError::Address(_)), "{bad}: {err}");
        }
        let view = LiveView::start("127.0.0.1:0", Mounting::default()).unwrap();
        assert_ne!(view.port(), 0);
        let taken = format!("127.0.0.1:{}", view.port());
        let err = LiveView::start(&taken, Mounting::default()).err().unwrap();
        assert!(err.to_string().contains(&taken), "{err}");
    }
}
