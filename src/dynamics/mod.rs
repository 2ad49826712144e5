//! Vehicle–track interaction (thesis sections 2.3, 3.3.2, Table 3.2): the bogie, the Hertz
//! wheel–rail contact and the rail irregularities. (The coupled time integration of DIFF is
//! not here yet.)

pub mod contact;
pub mod fe_track;
pub mod interaction;
pub mod irregularity;
pub mod modal_track;
pub mod spectrum;
pub mod vehicle;
