//! The flights the server keeps, so that a run the page asks for again with one more event
//! (a vehicle killed at t = 300 s) resumes from the moment before that event instead of
//! flying the mission from the start: a mission is deterministic, and a [`MissionState`]
//! flown on with new events is the run of the scenario that had them from the start
//! (`crates/mission/tests/mission_state.rs`).

use std::collections::VecDeque;
use std::ops::ControlFlow;
use std::sync::{Arc, Mutex, PoisonError};

use uavplan_mission::{
    MissionError, MissionOptions, MissionReport, MissionState, Scenario, TimedEvent,
};

/// How many flights are kept (the most recently used).
const KEPT: usize = 8;

/// Recent flights, shared by every page the server serves.
#[derive(Default)]
pub(crate) struct Flights {
    kept: Mutex<VecDeque<Flight>>,
}

/// One flight: the scenario and options it flew (all but the events, as a key), its events,
/// and its state at the start and after each moment it flew.
struct Flight {
    key: String,
    events: Vec<TimedEvent>,
    states: Vec<Arc<MissionState>>,
}

impl Flights {
    /// Flies `scenario` to its end, or with `until` only through the moments at or before
    /// that time (the report then ends there, in flight), from the latest kept state that
    /// this run shares with a kept flight and that is not past `until`.
    pub(crate) fn fly(
        &self,
        scenario: &Scenario,
        options: &MissionOptions,
        until: Option<f64>,
    ) -> Result<MissionReport, MissionError> {
        self.fly_watched(scenario, options, until, |state| {
            if until.is_some_and(|until| state.next_moment().is_some_and(|time| time > until)) {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        })
    }

    /// Flies `scenario` as [`Flights::fly`] does, from a kept state no later than `until`,
    /// showing `watch` the state before each moment (and once at the end); the flight stops
    /// where `watch` breaks. Returns the report of where it stopped.
    pub(crate) fn fly_watched(
        &self,
        scenario: &Scenario,
        options: &MissionOptions,
        until: Option<f64>,
        mut watch: impl FnMut(&MissionState) -> ControlFlow<()>,
    ) -> Result<MissionReport, MissionError> {
        let key = flight_key(scenario, options);
        let mut states = self.shared_states(&key, &scenario.events);
        // A kept flight may have flown past `until` (the whole run asked for before): resume
        // from the last state at or before it, so that the flight stops at `until` again.
        if let Some(until) = until {
            let at_or_before = states
                .iter()
                .enumerate()
                .take_while(|(i, state)| *i == 0 || state.now() <= until)
                .count();
            states.truncate(at_or_before);
        }
        let mut state = match states.last() {
            Some(kept) => {
                let mut state = MissionState::clone(kept);
                state.set_events(scenario.events.clone())?;
                state
            }
            None => {
                let state = MissionState::start(scenario, options)?;
                states.push(Arc::new(state.clone()));
                state
            }
        };
        while watch(&state).is_continue() {
            if state.next_moment().is_none() {
                // Marks the state as over, so that its report is complete.
                state.step()?;
                break;
            }
            state.step()?;
            states.push(Arc::new(state.clone()));
        }
        let report = state.report();
        self.keep(Flight {
            key,
            events: scenario.events.clone(),
            states,
        });
        Ok(report)
    }

    /// The kept states a run of these events can resume from: those of the kept flight with
    /// the same key up to the last moment before the first event where the two differ (the
    /// start state always, whatever the events).
    fn shared_states(&self, key: &str, events: &[TimedEvent]) -> Vec<Arc<MissionState>> {
        let mut kept = self.kept.lock().unwrap_or_else(PoisonError::into_inner);
        let Some(index) = kept.iter().position(|flight| flight.key == key) else {
            return Vec::new();
        };
        // The most recently used flight goes first, so that it is the last one dropped.
        let flight = kept.remove(index).expect("found above");
        let same = flight
            .events
            .iter()
            .zip(events)
            .take_while(|(a, b)| a == b)
            .count();
        let first_difference = [flight.events.get(same), events.get(same)]
            .into_iter()
            .flatten()
            .map(|e| e.time)
            .fold(f64::INFINITY, f64::min);
        let usable = flight
            .states
            .iter()
            .enumerate()
            .take_while(|(i, state)| {
                *i == 0 || (state.fired_events() <= same && state.now() < first_difference)
            })
            .count();
        let states = flight.states[..usable].to_vec();
        kept.push_front(flight);
        states
    }

    fn keep(&self, flight: Flight) {
        let mut kept = self.kept.lock().unwrap_or_else(PoisonError::into_inner);
        kept.retain(|other| other.key != flight.key || other.events != flight.events);
        kept.push_front(flight);
        kept.truncate(KEPT);
    }
}

/// What a flight depends on besides its events.
fn flight_key(scenario: &Scenario, options: &MissionOptions) -> String {
    let without_events = Scenario {
        events: Vec::new(),
        ..scenario.clone()
    };
    let world = serde_json::to_string(&without_events).expect("a scenario serializes");
    format!("{options:?} {world}")
}

#[cfg(test)]
mod tests {
    use super::*;
    use uavplan_mission::{Event, run_mission};

    fn scenario() -> Scenario {
        let path =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/fig2-4.ron");
        Scenario::load(&path).unwrap()
    }

    #[test]
    fn a_run_with_one_more_event_resumes_and_equals_a_fresh_run() {
        let flights = Flights::default();
        let options = MissionOptions::default();
        let mut scenario = scenario();
        let first = flights.fly(&scenario, &options, None).unwrap();
        assert_eq!(
            first.untimed(),
            run_mission(&scenario, &options).unwrap().untimed()
        );

        // Kill vehicle 1 at t = 100: only the states before t = 100 are shared.
        let at = scenario.events.partition_point(|e| e.time <= 100.0);
        scenario.events.insert(
            at,
            TimedEvent {
                time: 100.0,
                event: Event::VehicleLost(1),
            },
        );
        let key = flight_key(&scenario, &options);
        let shared = flights.shared_states(&key, &scenario.events);
        assert!(shared.len() > 1, "the moments before t = 100 are shared");
        assert!(shared.iter().all(|s| s.now() < 100.0));

        // In two parts, as the page asks: up to the kill, then the rest.
        let partial = flights.fly(&scenario, &options, Some(100.0)).unwrap();
        assert_eq!(partial.end, uavplan_mission::MissionEnd::InFlight);
        assert_eq!(partial.replans.last().unwrap().trigger, "VehicleLost(1)");
        assert_eq!(partial.end_time, 100.0);
        let rest = flights.fly(&scenario, &options, None).unwrap();
        assert_eq!(
            rest.untimed(),
            run_mission(&scenario, &options).unwrap().untimed()
        );
    }

    /// A run with `until` after a run of the whole mission resumed from the kept end and
    /// answered the whole mission, `complete`, whatever `until` was.
    #[test]
    fn until_stops_the_flight_even_when_a_kept_flight_went_further() {
        let flights = Flights::default();
        let options = MissionOptions::default();
        let scenario = scenario();
        let whole = flights.fly(&scenario, &options, None).unwrap();
        assert_eq!(whole.end, uavplan_mission::MissionEnd::Complete);
        for until in [300.0, 100.0, 10.0, 0.0, 150.0] {
            let partial = flights.fly(&scenario, &options, Some(until)).unwrap();
            let fresh = Flights::default()
                .fly(&scenario, &options, Some(until))
                .unwrap();
            assert_eq!(
                partial.end,
                uavplan_mission::MissionEnd::InFlight,
                "{until}"
            );
            assert_eq!(partial.untimed(), fresh.untimed(), "{until}");
            assert!(partial.replans.iter().all(|r| r.time <= until), "{until}");
            assert!(partial.replans.len() < whole.replans.len(), "{until}");
        }
    }

    #[test]
    fn flights_with_other_options_or_worlds_share_only_nothing() {
        let flights = Flights::default();
        let scenario = scenario();
        let options = MissionOptions::default();
        flights.fly(&scenario, &options, Some(0.0)).unwrap();
        let same = flights.shared_states(&flight_key(&scenario, &options), &scenario.events);
        assert_eq!(same.len(), 1, "the start state");
        let robust = MissionOptions {
            alpha: Some(1.0),
            ..options
        };
        assert!(
            flights
                .shared_states(&flight_key(&scenario, &robust), &scenario.events)
                .is_empty()
        );
        let mut moved = scenario.clone();
        moved.vehicles[0].speed *= 2.0;
        assert!(
            flights
                .shared_states(&flight_key(&moved, &options), &moved.events)
                .is_empty()
        );
    }

    #[test]
    fn only_the_most_recent_flights_are_kept() {
        let flights = Flights::default();
        let options = MissionOptions::default();
        let mut scenario = scenario();
        for i in 0..KEPT + 2 {
            scenario.name = format!("copy {i}");
            flights.fly(&scenario, &options, Some(0.0)).unwrap();
        }
        assert_eq!(flights.kept.lock().unwrap().len(), KEPT);
    }
}
