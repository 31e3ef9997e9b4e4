//! A mission flown step by step ([`MissionState`]) is the mission [`run_mission`] flies: to
//! the end as it is, and with an event set while it flies (from a clone taken at any moment)
//! as the scenario that had the event from the start.

mod common;

use common::shipped;
use uavplan_mission::{
    Event, MissionEnd, MissionOptions, MissionReport, MissionState, TimedEvent, run_mission,
};

fn fly_to_end(mut mission: MissionState) -> MissionReport {
    while mission.step().unwrap() {}
    mission.report()
}

#[test]
fn stepping_to_the_end_is_run_mission() {
    for name in ["fig2-4.ron", "all-events.ron"] {
        let scenario = shipped(name);
        let options = MissionOptions::default();
        let mut mission = MissionState::start(&scenario, &options).unwrap();
        assert_eq!(mission.report().end, MissionEnd::InFlight);
        // Each step flies to the moment announced before it.
        while let Some(next) = mission.next_moment() {
            assert!(mission.step().unwrap());
            assert_eq!(mission.now(), next);
        }
        assert!(!mission.step().unwrap());
        let stepped = mission.report();
        assert_eq!(
            stepped.untimed(),
            run_mission(&scenario, &options).unwrap().untimed(),
            "{name}"
        );
    }
}

/// At every moment of fig2-4, a clone of the state is given one more event (the first live
/// vehicle lost a second later) and flown to the end: the same as flying the scenario that
/// had the event from the start. The original flies on unchanged.
#[test]
fn an_event_set_in_flight_flies_as_if_it_had_been_there_from_the_start() {
    let scenario = shipped("fig2-4.ron");
    let options = MissionOptions::default();
    let mut mission = MissionState::start(&scenario, &options).unwrap();
    let mut tried = 0;
    loop {
        if let Some(&vehicle) = mission.live_vehicles().first() {
            let time = mission.now() + 1.0;
            let mut changed = mission.clone();
            changed
                .add_event(TimedEvent {
                    time,
                    event: Event::VehicleLost(vehicle),
                })
                .unwrap();
            let mut whole = scenario.clone();
            whole.events = changed.scenario().events.clone();
            assert_eq!(
                fly_to_end(changed).untimed(),
                run_mission(&whole, &options).unwrap().untimed(),
                "vehicle {vehicle} lost at t = {time}"
            );
            tried += 1;
        }
        if !mission.step().unwrap() {
            break;
        }
    }
    assert!(tried >= 5, "fig2-4 has several moments ({tried})");
    assert_eq!(
        mission.report().untimed(),
        run_mission(&scenario, &options).unwrap().untimed()
    );
}

#[test]
fn fired_events_cannot_change_and_new_ones_cannot_be_in_the_past() {
    let scenario = shipped("fig2-4.ron");
    let mut mission = MissionState::start(&scenario, &MissionOptions::default()).unwrap();
    while mission.fired_events() == 0 {
        assert!(mission.step().unwrap());
    }
    let fired = mission.fired_events();
    let now = mission.now();

    let mut rewritten = mission.scenario().events.clone();
    rewritten[0].time += 0.5;
    let error = mission.set_events(rewritten).unwrap_err();
    // fig2-4's first moment with events has one: vehicle 2 lost at t = 20.
    assert_eq!(fired, 1);
    assert_eq!(
        error.to_string(),
        format!("the 1 event fired by t = {now} cannot change")
    );

    let mut past = mission.scenario().events.clone();
    past.insert(
        fired,
        TimedEvent {
            time: now - 1.0,
            event: Event::RemoveTarget(1),
        },
    );
    let error = mission.set_events(past).unwrap_err();
    assert_eq!(
        error.to_string(),
        format!(
            "event RemoveTarget(1) at t = {} is before the mission time {now}",
            now - 1.0
        )
    );
    // Nothing changed.
    assert_eq!(mission.scenario().events, scenario.events);
}
