//! Opening the two services of a machine, with one builder for both sides so that their
//! quality-of-service settings cannot drift apart.

use core::time::Duration;

use iceoryx2::node::NodeCreationFailure;
use iceoryx2::prelude::*;
use iceoryx2::service::builder::event::{EventCreateError, EventOpenError, EventOpenOrCreateError};
use iceoryx2::service::builder::publish_subscribe::{
    PublishSubscribeCreateError, PublishSubscribeOpenError, PublishSubscribeOpenOrCreateError,
};
use iceoryx2::service::port_factory::{event, publish_subscribe};

use crate::{IoEvent, IpcConfig, IpcError, ServiceNames, Setpoint};

/// Wake-up id: new setpoints were published.
pub(crate) const EVENT_SETPOINTS: EventId = EventId::new(1);
/// Emitted by iceoryx2 when the publisher's notifier is created.
pub(crate) const EVENT_PUBLISHER_JOINED: EventId = EventId::new(2);
/// Emitted by iceoryx2 when the publisher's notifier is dropped (clean shutdown).
pub(crate) const EVENT_PUBLISHER_LEFT: EventId = EventId::new(3);
/// Emitted by iceoryx2 when the cleanup of a dead node removes the publisher's notifier.
pub(crate) const EVENT_PUBLISHER_DIED: EventId = EventId::new(4);
const EVENT_ID_MAX: usize = 7;

/// Notifiers per wake service: the publisher plus the short-lived ones iceoryx2 creates to
/// announce a dead notifier.
const MAX_NOTIFIERS: usize = 4;

/// Retries for the transient states iceoryx2 reports while another process creates, removes
/// or cleans up the same service.
const OPEN_ATTEMPTS: u32 = 50;
const OPEN_RETRY_DELAY: Duration = Duration::from_millis(10);

pub(crate) type PubSub = publish_subscribe::PortFactory<ipc::Service, Setpoint, ()>;
pub(crate) type Events = event::PortFactory<ipc::Service>;
pub(crate) type IoPubSub = publish_subscribe::PortFactory<ipc::Service, IoEvent, ()>;

pub(crate) fn create_node(
    names: &ServiceNames,
    config: &IpcConfig,
    role: &str,
) -> Result<Node<ipc::Service>, IpcError> {
    let node_error = |cause: String| IpcError::Node {
        service: names.setpoints_label(),
        cause,
    };
    let name = NodeName::new(&names.node_name(role))
        .map_err(|e| node_error(format!("invalid node name: {e:?}")))?;
    NodeBuilder::new()
        .name(&name)
        .config(&config.iceoryx2)
        // A library must not take SIGINT/SIGTERM away from the application.
        .signal_handling_mode(SignalHandlingMode::Disabled)
        .create::<ipc::Service>()
        .map_err(|e: NodeCreationFailure| node_error(e.to_string()))
}

pub(crate) fn open_setpoints(
    node: &Node<ipc::Service>,
    names: &ServiceNames,
    config: &IpcConfig,
) -> Result<PubSub, IpcError> {
    open_pubsub(node, names.setpoints(), names.setpoints_label(), config)
}

/// The I/O event service `contour/<machine>/io`, with the setpoint service's settings.
pub(crate) fn open_io(
    node: &Node<ipc::Service>,
    names: &ServiceNames,
    config: &IpcConfig,
) -> Result<IoPubSub, IpcError> {
    open_pubsub(node, names.io(), names.io_label(), config)
}

fn open_pubsub<T: ZeroCopySend + core::fmt::Debug + 'static>(
    node: &Node<ipc::Service>,
    name: &ServiceName,
    label: std::sync::Arc<str>,
    config: &IpcConfig,
) -> Result<publish_subscribe::PortFactory<ipc::Service, T, ()>, IpcError> {
    let mut attempt = 0;
    loop {
        let result = node
            .service_builder(name)
            .publish_subscribe::<T>()
            .subscriber_max_buffer_size(config.buffer_size.max(1))
            .history_size(config.history_size)
            .enable_safe_overflow(true)
            .max_publishers(1)
            .max_subscribers(config.max_subscribers.max(1))
            .open_or_create();
        match result {
            Ok(factory) => return Ok(factory),
            Err(e) if pubsub_transient(e) && attempt + 1 < OPEN_ATTEMPTS => {
                attempt += 1;
                std::thread::sleep(OPEN_RETRY_DELAY);
            }
            Err(e) => {
                return Err(IpcError::Service {
                    service: label,
                    cause: e.to_string(),
                    hint: pubsub_hint(e),
                });
            }
        }
    }
}

pub(crate) fn open_wake(
    node: &Node<ipc::Service>,
    names: &ServiceNames,
    config: &IpcConfig,
) -> Result<Events, IpcError> {
    let mut attempt = 0;
    loop {
        let result = node
            .service_builder(names.wake())
            .event()
            .event_id_max_value(EVENT_ID_MAX)
            .max_notifiers(MAX_NOTIFIERS)
            .max_listeners(config.max_subscribers.max(1))
            .notifier_created_event(EVENT_PUBLISHER_JOINED)
            .notifier_dropped_event(EVENT_PUBLISHER_LEFT)
            .notifier_dead_event(EVENT_PUBLISHER_DIED)
            .open_or_create();
        match result {
            Ok(factory) => return Ok(factory),
            Err(e) if event_transient(e) && attempt + 1 < OPEN_ATTEMPTS => {
                attempt += 1;
                std::thread::sleep(OPEN_RETRY_DELAY);
            }
            Err(e) => {
                return Err(IpcError::Service {
                    service: names.wake_label(),
                    cause: e.to_string(),
                    hint: event_hint(e),
                });
            }
        }
    }
}

const HINT_SAME_CONFIG: &str = "the service exists with smaller limits: give the publisher and \
     the subscriber the same IpcConfig";
const HINT_STALE: &str = "stale or half-created service, e.g. left by a process killed while \
     creating it: stop every process of this machine and remove the iceoryx2 files \
     (/dev/shm/iox2_* and the iceoryx2 root directory), or use another machine name";
const HINT_TYPE: &str = "the service carries another payload type: a peer built from another \
     contour-ipc version, or a stale service left by a crash";
const HINT_PERMISSIONS: &str = "the iceoryx2 files belong to another user";
const HINT_NODES: &str = "too many processes have the service open";

fn pubsub_transient(e: PublishSubscribeOpenOrCreateError) -> bool {
    use PublishSubscribeCreateError as C;
    use PublishSubscribeOpenError as O;
    match e {
        PublishSubscribeOpenOrCreateError::SystemInFlux => true,
        PublishSubscribeOpenOrCreateError::PublishSubscribeOpenError(o) => matches!(
            o,
            O::Interrupt
                | O::ServiceInCorruptedState
                | O::HangsInCreation
                | O::IsMarkedForDestruction
                | O::ExceedsMaxNumberOfNodes
        ),
        PublishSubscribeOpenOrCreateError::PublishSubscribeCreateError(c) => matches!(
            c,
            C::Interrupt | C::IsBeingCreatedByAnotherInstance | C::AlreadyExists
        ),
    }
}

fn pubsub_hint(e: PublishSubscribeOpenOrCreateError) -> &'static str {
    use PublishSubscribeCreateError as C;
    use PublishSubscribeOpenError as O;
    match e {
        PublishSubscribeOpenOrCreateError::SystemInFlux => "",
        PublishSubscribeOpenOrCreateError::PublishSubscribeOpenError(o) => match o {
            O::DoesNotSupportRequestedMinBufferSize
            | O::DoesNotSupportRequestedMinHistorySize
            | O::DoesNotSupportRequestedMinSubscriberBorrowedSamples
            | O::DoesNotSupportRequestedAmountOfPublishers
            | O::DoesNotSupportRequestedAmountOfSubscribers
            | O::DoesNotSupportRequestedAmountOfNodes
            | O::IncompatibleOverflowBehavior => HINT_SAME_CONFIG,
            O::IncompatibleTypes | O::IncompatibleMessagingPattern | O::VersionMismatch => {
                HINT_TYPE
            }
            O::ServiceInCorruptedState | O::HangsInCreation => HINT_STALE,
            O::InsufficientPermissions => HINT_PERMISSIONS,
            O::ExceedsMaxNumberOfNodes => HINT_NODES,
            _ => "",
        },
        PublishSubscribeOpenOrCreateError::PublishSubscribeCreateError(c) => match c {
            C::ServiceInCorruptedState | C::HangsInCreation => HINT_STALE,
            C::InsufficientPermissions => HINT_PERMISSIONS,
            C::SubscriberBufferMustBeLargerThanHistorySize => {
                "history_size must not exceed buffer_size"
            }
            _ => "",
        },
    }
}

fn event_transient(e: EventOpenOrCreateError) -> bool {
    use EventCreateError as C;
    use EventOpenError as O;
    match e {
        EventOpenOrCreateError::SystemInFlux => true,
        EventOpenOrCreateError::EventOpenError(o) => matches!(
            o,
            O::Interrupt
                | O::ServiceInCorruptedState
                | O::HangsInCreation
                | O::IsMarkedForDestruction
                | O::ExceedsMaxNumberOfNodes
        ),
        EventOpenOrCreateError::EventCreateError(c) => matches!(
            c,
            C::Interrupt | C::IsBeingCreatedByAnotherInstance | C::AlreadyExists
        ),
    }
}

fn event_hint(e: EventOpenOrCreateError) -> &'static str {
    use EventCreateError as C;
    use EventOpenError as O;
    match e {
        EventOpenOrCreateError::SystemInFlux => "",
        EventOpenOrCreateError::EventOpenError(o) => match o {
            O::DoesNotSupportRequestedAmountOfNotifiers
            | O::DoesNotSupportRequestedAmountOfListeners
            | O::DoesNotSupportRequestedMaxEventId
            | O::DoesNotSupportRequestedAmountOfNodes => HINT_SAME_CONFIG,
            O::IncompatibleMessagingPattern
            | O::IncompatibleNotifierCreatedEvent
            | O::IncompatibleNotifierDroppedEvent
            | O::IncompatibleNotifierDeadEvent
            | O::IncompatibleDeadline => HINT_TYPE,
            O::ServiceInCorruptedState | O::HangsInCreation => HINT_STALE,
            O::InsufficientPermissions => HINT_PERMISSIONS,
            O::ExceedsMaxNumberOfNodes => HINT_NODES,
            _ => "",
        },
        EventOpenOrCreateError::EventCreateError(c) => match c {
            C::ServiceInCorruptedState => HINT_STALE,
            C::InsufficientPermissions => HINT_PERMISSIONS,
            _ => "",
        },
    }
}
