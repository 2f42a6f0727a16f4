// Robot description as plain data (being written).
#pragma once
