//! The `ambkit` command-line interface: parses arguments, dispatches to one module
//! per `<domain> <verb>`, renders errors, and maps outcomes to exit codes
//! (0 success, 1 analysis failed, 2 bad input). It holds no physics.

mod actuator;
mod args;
mod capacity;
mod design;
mod error;
mod field;
mod lgmss;
mod lti;
mod output;
mod report;
mod rotor;
mod system;

use std::process::ExitCode;

use clap::Parser;

use crate::args::LgmssCommand;
use crate::args::{ActuatorCommand, CapacityCommand, Cli, Command, LtiCommand};
use crate::error::CliError;

fn main() -> ExitCode {
    // The sequential faer kernels are faster than its 2-thread default on the small
    // shared machines ambkit runs on (measured; see the lti benches).
    faer::set_global_parallelism(faer::Par::Seq);
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(err) => {
            let code = if err.use_stderr() { 2 } else { 0 };
            // Printing clap's own message can only fail on a closed stream.
            let _ = err.print();
            return ExitCode::from(code);
        }
    };
    match run(&cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(CliError::BrokenPipe) => ExitCode::SUCCESS,
        Err(err) => {
            let code = err.exit_code();
            eprintln!("{:?}", miette::Report::new(err));
            ExitCode::from(code)
        }
    }
}

fn run(cli: &Cli) -> Result<(), CliError> {
    match &cli.command {
        Command::Lti { command } => match command {
            LtiCommand::Eig(a) => lti::eig::run(a),
            LtiCommand::C2d(a) => lti::c2d::run(a),
            LtiCommand::Bode(a) => lti::bode::run(a),
            LtiCommand::Margins(a) => lti::margins::run(a),
            LtiCommand::Step(a) => lti::step::run(a),
        },
        Command::Actuator { command } => match command {
            ActuatorCommand::Analyze(a) => actuator::analyze::run(a),
            ActuatorCommand::ForceMap(a) => actuator::force_map::run(a),
            ActuatorCommand::Capacity(a) => capacity::actuator::run(a),
        },
        Command::Capacity { command } => match command {
            CapacityCommand::Table(a) => capacity::table::run(a),
        },
        Command::Design { command } => design::run(command),
        Command::Report(a) => report::run(a),
        Command::Lgmss { command } => match command {
            LgmssCommand::Model(a) => lgmss::model::run(a),
            LgmssCommand::Yaw(a) => lgmss::yaw::run(a),
            LgmssCommand::Control(a) => lgmss::control::run(a),
            LgmssCommand::Simulate(a) => lgmss::simulate::run(a),
        },
        Command::Field(a) => field::run(a),
        Command::Rotor { command } => rotor::run(command),
        Command::System { command } => system::run(command),
    }
}
