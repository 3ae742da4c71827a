#pragma once
/// \file StaticBedJanssen.h
/// The paper's "equivalent static systems": N particles poured into a box of fixed width W and
/// depth D and left to settle. Its result is F_base for that W (printed, and the last CSV rows).
///
///     StaticBed --config Drivers/Janssen/configs/fast.ini --set box.width=0.05 --output runs/static-0.05

#include "JanssenBed.h"

namespace janssen {

class StaticBedJanssen : public JanssenBed {
public:
    void declareConfig(ConfigSchema& schema) override {
        JanssenBed::declareConfig(schema);
        schema.setDefault("output.name", std::string("StaticBed"));
    }
};

} // namespace janssen
