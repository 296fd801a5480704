#pragma once
// Time as the safety layer sees it. Hardware runs on the steady clock; a simulated robot may
// run on a manual clock whose sleeps return at once, so recordings and tests take no wall time.

namespace fm::robot {

class Clock {
  public:
    virtual ~Clock() = default;
    [[nodiscard]] virtual double now() const = 0;  // seconds since an arbitrary origin
    virtual void sleepFor(double seconds) = 0;
};

class SteadyClock final : public Clock {
  public:
    [[nodiscard]] double now() const override;
    void sleepFor(double seconds) override;
};

// Simulated time: sleeping advances it; nothing else does.
class ManualClock final : public Clock {
  public:
    [[nodiscard]] double now() const override { return now_; }
    void sleepFor(double seconds) override {
        if (seconds > 0.0) {
            now_ += seconds;
        }
    }

  private:
    double now_ = 0.0;
};

}  // namespace fm::robot
